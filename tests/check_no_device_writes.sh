#!/bin/sh
# Fails if a script, test, benchmark or build file of the repository writes to a device node
# under /dev (a shell redirection, a tool's --out / -o, an fopen or open of a /dev path): CI
# runs as root, and the suites must not touch the machine's devices (issue 12). A test that
# needs a device node makes its own in its temporary directory.
#   check_no_device_writes.sh SOURCE_DIR
set -eu
root=$1
cd "$root"
d='/de''v/' # assembled, so that this file does not match its own patterns
hits=$(find tests examples tools models bench python .ci cmake CMakeLists.txt -type f \
         ! -path 'tests/fuzz/corpus*' ! -path 'tests/fuzz/findings*' ! -name check_no_device_writes.sh \
         \( -name '*.sh' -o -name '*.c' -o -name '*.h' -o -name '*.cmake' -o -name '*.sbatch' \
            -o -name '*.gp' -o -name '*.py' -o -name CMakeLists.txt -o -path '.ci/*' \) -print |
       sort | xargs grep -nE "([0-9&]?>>?[ ]*$d)|(--out[ =]+$d)|( -o[ ]+$d)|(open[(]\"$d)|(fopen[(]\"$d)" || true)
if [ -n "$hits" ]; then
  echo "writes to a device node:" >&2
  echo "$hits" >&2
  exit 1
fi
echo "no writes to ${d}* in $(find tests examples tools models bench python .ci cmake -type f | wc -l) files"
