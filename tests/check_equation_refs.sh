#!/bin/sh
# Every equation citation in the code resolves to a stated equation (issue 13).
#   check_equation_refs.sh SOURCE_DIR [--list]
# Scans src/*.c, src/*.h, src/urdf/*.[ch], include/*.h and README.md (in practice their
# comments and prose) for
# citations  Eq. N | Eq. (N) | Eqs. N-M | Eqs. N, M | Eqs. N and M  (a range cites N..M),
# qualified by the one word just before "Eq."/"Eqs." on the same line (docs/equations.md, "How
# equations are labelled and cited"):
#   none, "paper" or any other word  the paper   -> a line of docs/equations.md ending in "  (N)"
#   NEWEUL, Hughes                   that source -> a line of docs/equations.md ending in "  (NEWEUL N)"
#   a header name, e.g. msd_robotics.h           -> a line of include/ (or src/) <name> ending in "  (N)"
# (a label: two or more blanks, then the parenthesised label, then only blanks to the end of the
# line; a citation that happens to end a line, "... Eq. (2)", is not a label)
# and fails, naming file:line, when a label is missing or defined more than once, or when
# "Eq."/"Eqs." has no number after it on its line. --list prints every citation and its target.
# Writes nothing: no files, output on stdout and stderr only.
set -eu
root=${1:?usage: check_equation_refs.sh SOURCE_DIR [--list]}
list=${2:-}
cd "$root"
doc=docs/equations.md
set -- src/*.c src/*.h src/urdf/*.c src/urdf/*.h include/*.h README.md
if [ ! -f "$doc" ]; then
  echo "FAIL: $doc is missing" >&2
  exit 1
fi
set -f # words of comment lines ("*") must not glob

# check FILE LINE SOURCE NUMBER: one line "ok ..." or "FAIL ..." on stdout
check() {
  case $3 in
    paper) target=$doc label=$4 ;;
    NEWEUL | Hughes) target=$doc label="$3 $4" ;;
    *.h)
      target=include/$3
      if [ ! -f "$target" ]; then target=src/$3; fi
      label=$4
      if [ ! -f "$target" ]; then
        echo "FAIL $1:$2: $3 Eq. $4: no header $3 in include/ or src/"
        return
      fi
      ;;
  esac
  count=$(grep -c "[[:space:]][[:space:]]($label)[[:space:]]*\$" "$target" || true)
  if [ "$count" -eq 1 ]; then
    echo "ok $1:$2: $3 Eq. $4 -> $target ($label)"
  elif [ "$count" -eq 0 ]; then
    echo "FAIL $1:$2: $3 Eq. $4 cited, but no line of $target ends in \"  ($label)\""
  else
    echo "FAIL $1:$2: $3 Eq. $4 cited, and \"($label)\" ends $count lines of $target (must be one)"
  fi
}

# the source named by the word before "Eq."
qualifier() {
  w=${1#(}
  w=${w#\`} # markdown code: `NEWEUL Eq. 16`
  w=${w%,}
  case $w in
    NEWEUL | Hughes) echo "$w" ;;
    *.h) echo "$w" ;;
    *) echo paper ;;
  esac
}

# scan FILE LINE TEXT: check every citation on one line
scan() {
  file=$1 ln=$2
  prev='' src='' want=0 strict=0 after=0
  for word in $3; do
    if [ "$after" -eq 1 ]; then # a number was complete: "and" continues the list
      after=0
      if [ "$word" = and ]; then
        want=1 strict=0 prev=$word
        continue
      fi
    fi
    if [ "$want" -eq 1 ]; then
      want=0
      # (N) or N, optionally -(M) or -M, then the rest of the word
      parsed=$(printf '%s\n' "$word" |
        sed -n 's/^(\{0,1\}\([0-9][0-9]*\))\{0,1\}\(-(\{0,1\}\([0-9][0-9]*\))\{0,1\}\)\{0,1\}\(.*\)$/\1 \3 |\4/p')
      if [ -z "$parsed" ]; then
        if [ "$strict" -eq 1 ]; then
          echo "FAIL $file:$ln: \"Eq.\" without a number after it: \"$prev $word\""
        fi
        prev=$word
        continue
      fi
      range=${parsed%%|*} rest=${parsed#*|} # range: "N M " or "N  "
      first=${range%% *} last=${range#* }
      last=${last% }
      last=${last:-$first}
      if [ "$last" -lt "$first" ] || [ $((last - first)) -gt 50 ]; then
        echo "FAIL $file:$ln: bad range $first-$last"
      else
        i=$first
        while [ "$i" -le "$last" ]; do
          check "$file" "$ln" "$src" "$i"
          i=$((i + 1))
        done
      fi
      case $word in
        *'),') ;; # "(Eqs. 44-45), evaluated": the comma belongs to the sentence
        *)
          case $rest in
            ,) want=1 strict=0 ;; # "Eqs. 39, 46-47": a number may follow
            '' | ')') after=1 ;;  # "Eqs. 6 and 19": "and" may follow
          esac
          ;;
      esac
      prev=$word
      continue
    fi
    case $word in
      Eq. | Eqs.) src=$(qualifier "$prev") want=1 strict=1 ;;
      *Eq. | *Eqs.) src=paper want=1 strict=1 ;; # "(Eq." and the like: nothing qualifies it
    esac
    prev=$word
  done
  if [ "$want" -eq 1 ] && [ "$strict" -eq 1 ]; then
    echo "FAIL $file:$ln: \"Eq.\" at the end of the line: put the number on the same line"
  fi
}

report=$(
  for f in "$@"; do
    grep -n 'Eqs\{0,1\}\.' "$f" | while IFS= read -r hit; do
      scan "$f" "${hit%%:*}" "${hit#*:}"
    done || true
  done
)
fails=$(printf '%s\n' "$report" | grep '^FAIL' || true)
total=$(printf '%s\n' "$report" | grep -c -e '^ok' -e '^FAIL' || true)
if [ "$list" = --list ]; then
  printf '%s\n' "$report"
fi
if [ -n "$fails" ]; then
  printf '%s\n' "$fails" >&2
  echo "$(printf '%s\n' "$fails" | grep -c .) of $total equation citations do not resolve" >&2
  exit 1
fi
if [ "$total" -eq 0 ]; then
  echo "FAIL: no equation citations found (is $root the source directory?)" >&2
  exit 1
fi
echo "all $total equation citations resolve ($doc, include/)"
