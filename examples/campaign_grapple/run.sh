#!/bin/sh
# run.sh - the grapple campaign: 1000 runs of the grapple_13 manoeuvre (grapple.scn: the
# 13-link grapple and dexterous arms on a 10 t base, 80 s at dt = 0.005 s with RK4) with the
# link masses +-5 %, the joint-controller gains +-10 % and the initial base rates dispersed
# (grapple.disp), on every core with GNU parallel (tools/msd_mc/run_parallel.sh), then a
# histogram of the worst base attitude excursion (histogram.gp, gnuplot).
#
#   examples/campaign_grapple/run.sh [BUILD_DIR [OUTDIR [JOBS]]]
#
# BUILD_DIR holds tools/msd-mc and tools/msd-mc-merge (default: build); OUTDIR (default
# campaign_grapple) receives the shards, campaign.csv, summary.txt and campaign_grapple.png;
# JOBS defaults to the number of cores. About 0.17 s of CPU per run: 1000 runs take about
# 3 minutes on one core, 1.5 on two. Extra runs: RUNS=0:100 for a quick look.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
out=${2:-campaign_grapple}
jobs=${3:-}
if [ -z "$jobs" ]; then
    if [ -n "$(command -v nproc)" ]; then jobs=$(nproc); else jobs=1; fi
fi
model=$here/../../models/grapple_13.urdf
mc=$build/tools/msd-mc
sim_opts="--dt 0.005 --t-end 80"
runs_opt=
[ -z "${RUNS:-}" ] || runs_opt="--runs $RUNS"
# shellcheck disable=SC2086 # the options are words
MSD_MC=$mc MSD_MC_MERGE=$build/tools/msd-mc-merge \
    sh "$here/../../tools/msd_mc/run_parallel.sh" -j "$jobs" "$model" "$here/grapple.scn" \
    "$here/grapple.disp" "$out" $sim_opts $runs_opt
# the nominal run (the same manoeuvre without dispersions) for the picture
printf 'seed 0\nruns 1\n' > "$out/nominal.disp"
# shellcheck disable=SC2086
"$mc" "$model" --scenario "$here/grapple.scn" --dispersions "$out/nominal.disp" $sim_opts \
    --quiet --out "$out/nominal.csv"
nominal=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "att_max_deg") c = i } NR == 2 { print $c }' "$out/nominal.csv")
gnuplot -e "csv='$out/campaign.csv'" -e "png='$out/campaign_grapple.png'" -e "nominal=$nominal" \
    -e "heading='grapple_13 manoeuvre: link masses +-5 %, joint gains (wn, zeta) +-10 %, base rates 2e-4 rad/s (1 sigma)'" \
    "$here/histogram.gp"
echo "run.sh: nominal worst attitude excursion $nominal deg; histogram $out/campaign_grapple.png"
