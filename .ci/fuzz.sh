#!/usr/bin/env bash
# Fuzzing: builds the libFuzzer targets of tests/fuzz/ with clang (ASan + UBSan) in their own
# build directory, replays the seeds and findings of the two all-in-one targets, and runs each
# fast target for a short time, failing on any crash, sanitizer report, invariant violation or
# timeout. Prints the executions run, their rate and the coverage reached (libFuzzer's final
# cov: and ft:).
#
#   .ci/fuzz.sh                      every fast target; FUZZ_BUDGET s in all (default 240, what
#                                    CI spends), split evenly, at least FUZZ_MIN s (default 10)
#                                    per target: 16 s each for the 15 targets
#   FUZZ_TIME=600 .ci/fuzz.sh        600 s per target instead
#   FUZZ_TIME=600 .ci/fuzz.sh fuzz_step fuzz_urdf    some targets (fuzz_numeric, fuzz_robotics:
#                                    the slow all-in-one targets, fuzzed only when named)
# Environment: FUZZ_TIME (s per target), FUZZ_BUDGET, FUZZ_MIN, FUZZ_BUILD (build dir, default
#   build-fuzz), FUZZ_TIMEOUT (s allowed per input, default 10), MSD_FUZZ_TOLERATE_KNOWN=1
#   (known library bugs are noted instead of failing; see tests/fuzz/README.md). While a
#   finding in tests/fuzz/findings/README.md is open, the targets that meet it may tolerate it
#   by default (`tolerated` below; the notes are printed; none is open today, so every target is
#   strict); MSD_FUZZ_TOLERATE_KNOWN=0 makes them strict.
# New corpus entries go to <build>/corpus/<target> (kept between runs, so coverage
# accumulates); crashes to <build>/artifacts/. Reproduce one with
#   <build>/fuzz_step <build>/artifacts/fuzz_step-crash-...   (MSD_FUZZ_DUMP=1: the model)
set -euo pipefail
cd "$(dirname "$0")/.."
bdir=${FUZZ_BUILD:-build-fuzz}
timeout_per=${FUZZ_TIMEOUT:-10}
fast=(fuzz_model fuzz_state fuzz_diagnostics fuzz_derivatives fuzz_step
      fuzz_kinematics fuzz_jacobian fuzz_mass_derivative fuzz_coriolis fuzz_inverse_dynamics
      fuzz_linearize fuzz_second_order fuzz_matrix fuzz_urdf fuzz_scenario)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${fast[@]}")
if [ -n "${FUZZ_TIME:-}" ]; then
  time_per=$FUZZ_TIME
else
  time_per=$(( ${FUZZ_BUDGET:-240} / ${#targets[@]} ))
  [ "$time_per" -ge "${FUZZ_MIN:-10}" ] || time_per=${FUZZ_MIN:-10}
fi

if [ -z "$(command -v clang)" ]; then
  echo ".ci/fuzz.sh: clang not found (apt-get install clang)" >&2
  exit 1
fi

echo "=== build ($bdir, clang, -fsanitize=fuzzer,address,undefined; log: $bdir/build.log)"
mkdir -p "$bdir/artifacts"
{ cmake -S tests/fuzz -B "$bdir" -DMSD_FUZZ=ON -DCMAKE_C_COMPILER=clang \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo && cmake --build "$bdir" -j2; } >"$bdir/build.log" 2>&1 || {
  tail -40 "$bdir/build.log" >&2
  exit 1
}

# the seeds of each target: tests/fuzz/corpus_<name without fuzz_>; a target that meets an
# open finding (tests/fuzz/findings/README.md) may be listed in `tolerated` until it is fixed
# (echo 1 for it). None is listed: the last open ones (msd_mass_matrix against the kinematics at
# large joint angles and nearly parallel axes, and msd_eigenvalues' two) are fixed.
seeds_of() { echo "tests/fuzz/corpus_${1#fuzz_}"; }
tolerated() {
  echo 0
}

status=0
summary=()

# Replay (no fuzzing): the seeds of the all-in-one targets (their regress_* inputs are fixed
# findings) and the findings of every target (tests/fuzz/findings: the top-level files are
# fuzz_robotics inputs, findings/<target>/ those of one target), each input once.
if [ $# -eq 0 ]; then
  replay=()
  for f in tests/fuzz/corpus_numeric/*; do replay+=("fuzz_numeric $f"); done
  for f in tests/fuzz/corpus_robotics/* tests/fuzz/findings/*; do
    if [ -f "$f" ] && [ "${f##*/}" != README.md ]; then
      replay+=("fuzz_robotics $f")
    fi
  done
  for d in tests/fuzz/findings/*/; do
    if [ -d "$d" ]; then
      for f in "$d"*; do replay+=("$(basename "$d") $f"); done
    fi
  done
  echo "=== replay: ${#replay[@]} inputs of the seeds of fuzz_numeric, fuzz_robotics and the findings"
  log="$bdir/replay.log"
  : >"$log"
  failed=0
  for item in "${replay[@]}"; do
    t=${item%% *}
    f=${item#* }
    MSD_FUZZ_TOLERATE_KNOWN=${MSD_FUZZ_TOLERATE_KNOWN:-$(tolerated "$t")} \
      "$bdir/$t" -timeout="$timeout_per" -rss_limit_mb=2048 "$f" >>"$log" 2>&1 || {
      echo "FAILED: $t $f" >&2
      failed=$((failed + 1))
    }
  done
  grep -E 'known bug \(tolerated\)' "$log" | sed 's/^/  /' | sort -u || true
  if [ "$failed" -ne 0 ]; then
    status=1
    summary+=("replay: FAILED, $failed of ${#replay[@]} inputs (log: $log)")
  else
    summary+=("replay: ok, ${#replay[@]} inputs")
  fi
fi

for t in "${targets[@]}"; do
  case "$t" in
    fuzz_urdf) extra=(-max_len=16384 -dict=tests/fuzz/urdf.dict) ;;
    fuzz_scenario) extra=(-max_len=4096) ;;
    # the numeric API: an input's cost grows with n (to 100 times), so libFuzzer is told to
    # schedule the fast inputs more (up to 30 times; README.md: speed)
    fuzz_model|fuzz_state|fuzz_diagnostics|fuzz_derivatives|fuzz_step|fuzz_numeric|\
    fuzz_robotics|fuzz_kinematics|fuzz_jacobian|fuzz_mass_derivative|fuzz_coriolis|\
    fuzz_inverse_dynamics|fuzz_linearize|fuzz_second_order|fuzz_matrix)
      extra=(-max_len=4096 -entropic_scale_per_exec_time=1) ;;
    *) echo ".ci/fuzz.sh: unknown target $t" >&2; exit 2 ;;
  esac
  seeds=$(seeds_of "$t")
  work="$bdir/corpus/$t"
  mkdir -p "$work"
  log="$bdir/$t.log"
  echo "=== $t: ${time_per} s (log: $log)"
  rc=0
  MSD_FUZZ_TOLERATE_KNOWN=${MSD_FUZZ_TOLERATE_KNOWN:-$(tolerated "$t")} \
  "$bdir/$t" -max_total_time="$time_per" -timeout="$timeout_per" -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$bdir/artifacts/$t-" "${extra[@]}" \
    "$work" "$seeds" >"$log" 2>&1 || rc=$?
  done_line=$(grep -E '^#[0-9]+[[:space:]]+(DONE|pulse|NEW|REDUCE|INITED)' "$log" | tail -1 || true)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  [ -n "$execs" ] || execs=$(echo "$done_line" | sed -n 's/^#\([0-9]*\).*/\1/p')
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(echo "$done_line" | sed -n 's/.* cov: \([0-9]*\).*/\1/p')
  ft=$(echo "$done_line" | sed -n 's/.* ft: \([0-9]*\).*/\1/p')
  corp=$(echo "$done_line" | sed -n 's/.* corp: \([^ ]*\).*/\1/p')
  grep -E 'known bug \(tolerated\)' "$log" | sed 's/^/  /' | sort -u || true
  if [ "$rc" -ne 0 ]; then
    echo "FAILED: $t exited with $rc; the end of its log:" >&2
    grep -vE '^#[0-9]+[[:space:]]+(NEW|REDUCE|pulse)' "$log" | tail -40 >&2
    status=1
    summary+=("$t: FAILED after ${execs:-?} executions (cov ${cov:-?}, ft ${ft:-?}); crash in $bdir/artifacts/")
  else
    summary+=("$t: ok, ${execs:-?} executions in ${time_per} s (${rate:-?}/s), cov ${cov:-?}, ft ${ft:-?}, corpus ${corp:-?}")
  fi
done

echo "=== summary"
printf '%s\n' "${summary[@]}"
exit $status
