#!/bin/sh
# check_rooms_selftest.sh - .ci/check_rooms.sh on tiny fixtures compiled here: a clean graph
# passes; planted circles of two and of three files (one in a subdirectory), a stage room
# calling the public API, a stale known circle and a malformed rooms file fail with their
# messages; a known circle is reported without failing; a function named only in a header's
# comment is not public API; an object without its source is ignored.
#   check_rooms_selftest.sh SOURCE_DIR WORK_DIR CC [NM]
# Writes only under WORK_DIR (emptied first).
set -eu
root=$1
work=$2
cc=$3
NM=${4:-nm}
export NM
check=$root/.ci/check_rooms.sh
rm -rf "$work"
mkdir -p "$work/inc"
TMPDIR=$work
export TMPDIR
cat >"$work/inc/api.h" <<'EOF'
/* the fixture's public API; fx_hidden(int) is named in this comment only */
int fx_api(int x); // and fx_line_comment(int) in this one
EOF
failures=0

# unit CASE FILE FN [CALLEE...]: CASE/src/FILE defines FN, which calls each CALLEE
unit() {
  d=$work/$1 file=$2 fn=$3
  shift 3
  mkdir -p "$(dirname "$d/src/$file")" "$(dirname "$d/obj/src/$file")"
  {
    echo '#include "api.h"'
    for c in "$@"; do echo "int $c(int x);"; done
    echo "int $fn(int x)"
    echo "{"
    echo "    int s = x;"
    for c in "$@"; do echo "    s += $c(x);"; done
    echo "    return s;"
    echo "}"
  } >"$d/src/$file"
  "$cc" -c -I"$work/inc" "$d/src/$file" -o "$d/obj/src/$file.o"
}

# expect CASE ROOMS_TEXT RC PATTERN...: the checker's exit status is RC and its output holds
# every PATTERN (fixed strings)
expect() {
  d=$work/$1 want=$3
  printf '%s\n' "$2" >"$d/rooms.txt"
  shift 3
  rc=0
  sh "$check" -r "$d/rooms.txt" -s "$d/src" -i "$work/inc" "$d/obj" >"$d/out.txt" 2>&1 || rc=$?
  ok=1
  [ "$rc" = "$want" ] || ok=0
  for p in "$@"; do grep -qF -- "$p" "$d/out.txt" || ok=0; done
  if [ $ok = 1 ]; then
    echo "ok: $(basename "$d") (exit $rc)"
  else
    echo "FAILED: $(basename "$d"): exit $rc (want $want), output:"
    sed 's/^/    /' "$d/out.txt"
    failures=$((failures + 1))
  fi
}

# clean: a -> b -> c, the stage room c calls a function named only in comments, d (not a
# stage) calls the public API
unit clean a.c fx_api fx_b
unit clean b.c fx_b fx_c
unit clean c.c fx_c fx_hidden fx_line_comment
unit clean sub/d.c fx_d fx_api
unit clean e.c fx_hidden
unit clean f.c fx_line_comment
expect clean "stage c.c" 0 "0 circle(s)" "a.c -> b.c: fx_b" "sub/d.c -> a.c: fx_api" \
  "0 call(s) of the public API from a stage room: ok"

# a circle of two files
unit two a.c fx_api fx_b
unit two b.c fx_b fx_api
expect two "" 1 "CIRCLE between the files of src/: a.c -> b.c -> a.c" "  a.c -> b.c: fx_b" \
  "  b.c -> a.c: fx_api" "1 circle(s) (0 known)" "FAILED"

# a circle of three files, one of them in a subdirectory, beside a clean file
unit three a.c fx_a fx_b
unit three b.c fx_b fx_d
unit three sub/d.c fx_d fx_a
unit three e.c fx_e fx_a
expect three "" 1 "CIRCLE between the files of src/: a.c -> b.c -> sub/d.c -> a.c" "1 circle(s)"

# two separate circles: both reported
unit twice a.c fx_a fx_b
unit twice b.c fx_b fx_a
unit twice c.c fx_c fx_d
unit twice d.c fx_d fx_c
expect twice "" 1 "CIRCLE between the files of src/: a.c -> b.c -> a.c" \
  "CIRCLE between the files of src/: c.c -> d.c -> c.c" "2 circle(s)"

# a stage room calls the public API
unit stage a.c fx_api
unit stage c.c fx_c fx_api
expect stage "# comment
stage c.c" 1 "STAGE ROOM CALLS THE PUBLIC API: c.c calls fx_api (declared in include/, defined in a.c)" \
  "1 call(s) of the public API from a stage room: FAILED"
# ... which is fine when c.c is not a stage room
expect stage "stage a.c" 0 "0 call(s) of the public API from a stage room: ok"

# a known circle is reported and passes; once gone, its line fails as stale
expect two "known-circle b.c a.c -- being removed" 0 "known circle (.ci/rooms.txt: being removed): a.c -> b.c -> a.c" \
  "1 circle(s) (1 known)"
expect clean "known-circle a.c b.c -- being removed" 1 \
  "STALE known circle in" "a.c b.c are no longer in a circle (being removed): delete the line"
# a known circle of two files does not excuse a larger one
expect three "known-circle a.c b.c -- not this one" 1 "CIRCLE between the files of src/: a.c -> b.c -> sub/d.c -> a.c" "1 circle(s) (0 known)"

# an object whose source is gone is ignored (its calls make no circle)
unit stale a.c fx_a fx_gone
unit stale gone.c fx_gone fx_a
expect stale "" 1 "CIRCLE between the files of src/: a.c -> gone.c -> a.c"
rm "$work/stale/src/gone.c"
expect stale "" 0 "note: stale object of gone.c" "0 circle(s)"

# a rooms file line that is not understood
expect clean "stages c.c" 2 "line not understood: stages c.c"

echo "$failures failure(s)"
[ "$failures" -eq 0 ]
