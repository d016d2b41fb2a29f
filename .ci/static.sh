#!/usr/bin/env bash
# Static analysis of src/: clang-tidy (.clang-tidy; compile_commands.json from a configure in
# its own build directory) and cppcheck. Fails on any finding that is not listed, with its
# reason, in .ci/clang-tidy-suppressions.txt or .ci/cppcheck-suppressions.xml.
#   .ci/static.sh [build-dir]        (default build-static)
set -euo pipefail
cd "$(dirname "$0")/.."
bdir=${1:-build-static}
supp_tidy=.ci/clang-tidy-suppressions.txt
supp_cpp=.ci/cppcheck-suppressions.xml

for tool in clang clang-tidy cppcheck cmake; do
  [ -n "$(command -v "$tool")" ] || { echo ".ci/static.sh: $tool not found (apt-get install clang clang-tidy cppcheck cmake)" >&2; exit 1; }
done
echo "clang-tidy: $(clang-tidy --version | sed -n 's/.*LLVM version \([0-9.]*\).*/\1/p' | head -1), $(cppcheck --version)"

mkdir -p "$bdir"
cmake -S . -B "$bdir" -DCMAKE_C_COMPILER=clang -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  -DMSD_BUILD_TESTS=OFF -DMSD_BUILD_EXAMPLES=OFF -DMSD_BUILD_TOOLS=OFF -DMSD_BUILD_BENCH=OFF >"$bdir/configure.log"
status=0

# ---- clang-tidy: one run per translation unit, two at a time ----
echo "=== clang-tidy (src/*.c, src/*/*.c)"
out="$bdir/clang-tidy"
rm -rf "$out"
mkdir -p "$out"
export bdir out
shopt -s nullglob
tus=(src/*.c src/*/*.c)
shopt -u nullglob
# results are kept (and suppressions matched) by basename: two TUs may not share one
dups=$(printf '%s\n' "${tus[@]}" | xargs -n 1 basename | sort | uniq -d)
[ -z "$dups" ] || { echo ".ci/static.sh: translation units with the same name: $dups" >&2; exit 1; }
printf '%s\n' "${tus[@]}" | xargs -P 2 -I{} sh -c \
  'clang-tidy -p "$bdir" --quiet "$1" >"$out/$(basename "$1").txt" 2>"$out/$(basename "$1").err"; echo $? >"$out/$(basename "$1").rc"' _ {}

# Suppression entries: check | file | fragment | tu | why
declare -a s_check s_file s_frag s_tu s_used
while IFS= read -r entry; do
  case "$entry" in ''|'#'*) continue ;; esac
  IFS=$'\x1f' read -r c f g t _ <<<"${entry// | /$'\x1f'}"
  s_check+=("$c"); s_file+=("$f"); s_frag+=("$g"); s_tu+=("$t"); s_used+=(0)
done <"$supp_tidy"

findings=0
suppressed=0
declare -A seen
for txt in "$out"/*.txt; do
  tu=$(basename "$txt" .txt)
  if [ "$(cat "${txt%.txt}.rc")" != 0 ] && grep -qs "error:" "$txt" "${txt%.txt}.err"; then
    if grep -qE "clang-diagnostic-error|Error while processing" "$txt" "${txt%.txt}.err"; then
      echo "clang-tidy could not process $tu:" >&2
      cat "${txt%.txt}.err" >&2
      status=1
    fi
  fi
  while IFS= read -r line; do
    [[ "$line" =~ ^(.+):([0-9]+):([0-9]+):\ (warning|error):\ (.*)\ \[([^]]+)\]$ ]] || continue
    file=${BASH_REMATCH[1]}; ln=${BASH_REMATCH[2]}; col=${BASH_REMATCH[3]}; checks=${BASH_REMATCH[6]}
    src=""
    [ ! -f "$file" ] || src=$(sed -n "${ln}p" "$file")
    hit=-1
    for i in "${!s_check[@]}"; do
      case ",$checks," in *",${s_check[$i]},"*) ;; *) continue ;; esac
      case "$file" in *"${s_file[$i]}") ;; *) continue ;; esac
      case "$src" in *"${s_frag[$i]}"*) ;; *) continue ;; esac
      [ "${s_tu[$i]}" = "*" ] || [ "${s_tu[$i]}" = "$tu" ] || continue
      hit=$i
      break
    done
    key="$file:$ln:$col:$checks"
    if [ "$hit" -ge 0 ]; then
      s_used[$hit]=1
      suppressed=$((suppressed + 1))
      continue
    fi
    [ -z "${seen[$key]:-}" ] || continue
    seen[$key]=1
    findings=$((findings + 1))
    echo "$line"
    echo "    $src"
  done <"$txt"
done
for i in "${!s_check[@]}"; do
  [ "${s_used[$i]}" = 1 ] || echo "note: stale clang-tidy suppression (no longer matches): ${s_check[$i]} | ${s_file[$i]} | ${s_frag[$i]}"
done
echo "clang-tidy: $findings finding(s), $suppressed suppressed by $supp_tidy"
[ "$findings" -eq 0 ] || status=1

# ---- cppcheck ----
echo "=== cppcheck (src/)"
if ! cppcheck --enable=warning,style,performance,portability --std=c11 --language=c \
     -Iinclude -Isrc -DMSD_MAX_LINKS=16 --suppress-xml="$supp_cpp" --error-exitcode=1 --quiet \
     --template='{file}:{line}:{column}: {severity}: {message} [{id}]' src/; then
  echo "cppcheck: findings above" >&2
  status=1
else
  echo "cppcheck: no finding"
fi

[ "$status" -eq 0 ] && echo "=== static analysis clean" || echo "=== static analysis FAILED" >&2
exit $status
