#!/bin/sh
# check_architecture.sh ROOT - docs/architecture.md stays the map of the house (issue 13):
#  1. every file of src/ (and src/urdf/) is named on it, and it names no file src/ lacks;
#  2. every public function (declared in include/*.h) is listed in the row of the room that
#     defines it ("| `room` | ... `msd_name` ...");
#  3. every src/ file the README names exists.
# Reads only; writes nothing. Exit 1 with one line per mismatch.
set -eu
root=$1
doc=$root/docs/architecture.md
status=0
fail() {
  echo "check_architecture: $*" >&2
  status=1
}
[ -f "$doc" ] || { fail "docs/architecture.md is missing"; exit 1; }

# 1. the files of src/, as named on the page (relative to src/)
for f in "$root"/src/*.c "$root"/src/*.h "$root"/src/urdf/*.c "$root"/src/urdf/*.h; do
  [ -e "$f" ] || continue
  rel=${f#"$root"/src/}
  grep -q "\`$rel\`" "$doc" || fail "src/$rel is not on docs/architecture.md"
done
# rooms the page lists in its tables that src/ lacks
for rel in $(sed -n 's/^| `\([a-z_/]*\.[ch]\)` |.*/\1/p' "$doc" | sort -u); do
  [ -e "$root/src/$rel" ] || fail "docs/architecture.md lists $rel, which is not in src/"
done

# 1b. the kinds: stage rows = the stage rooms of .ci/rooms.txt; every API row defines a public
# function (checked in 2 through the function rows)
rooms=$root/.ci/rooms.txt
doc_stages=$(sed -n 's/^| `\([a-z_/]*\.c\)` | stage |.*/\1/p' "$doc" | sort)
ci_stages=$(sed -n 's/^stage \([a-z_/]*\.c\)$/\1/p' "$rooms" | sort)
[ "$doc_stages" = "$ci_stages" ] ||
  fail "the stage rooms of docs/architecture.md ($(echo $doc_stages)) are not those of .ci/rooms.txt ($(echo $ci_stages))"
for rel in $(sed -n 's/^| `\([a-z_/]*\.c\)` | API |.*/\1/p' "$doc"); do
  if ! grep -qE "^\| \`$rel\` \| \`msd_" "$doc"; then
    fail "$rel is an API room on docs/architecture.md but no public function is listed in it"
  fi
done

# 2. public functions: declarations start at column 0 with their return type
funcs=$(grep -hE '^[a-z][a-z0-9_ *]*[ *]msd_[a-z0-9_]+\(' "$root"/include/*.h |
  sed -E 's/.*[ *](msd_[a-z0-9_]+)\(.*/\1/' | sort -u)
[ -n "$funcs" ] || fail "no public function found in include/"
for fn in $funcs; do
  # the definition: at column 0, not a declaration (no ';' on the line)
  def=$(grep -lE "^[a-z][a-z0-9_ *]*[ *]$fn\(" "$root"/src/*.c "$root"/src/urdf/*.c |
    while read -r file; do
      if grep -E "^[a-z][a-z0-9_ *]*[ *]$fn\(" "$file" | grep -qv ';'; then echo "$file"; fi
    done)
  if [ -z "$def" ]; then
    fail "$fn (include/) is defined nowhere in src/"
    continue
  fi
  room=${def#"$root"/src/}
  grep -E "^\| \`$room\` \|" "$doc" | grep -q "\`$fn\`" ||
    fail "$fn is defined in src/$room but not listed in that room's row of docs/architecture.md"
done

# 3. src/ files named by the README
for rel in $(grep -oE 'src/[a-z_/]+\.[ch]\b' "$root/README.md" | sort -u); do
  [ -e "$root/$rel" ] || fail "README.md names $rel, which does not exist"
done
exit $status
