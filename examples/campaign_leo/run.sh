#!/bin/sh
# run.sh - the LEO capture campaign: 500 runs of examples/leo_grapple.scn (the 7-joint arm on
# a 500 km circular orbit with point-mass gravity, three reaction wheels holding the base,
# capturing a 150 kg tumbling target), 60 s at dt = 0.005 s with RK4, with the target's tumble
# rate (2 to 6 deg/s) and the capture time (5 to 15 s) dispersed (leo.disp), on every core with
# GNU parallel (tools/msd_mc/run_parallel.sh), then a histogram of the worst base attitude
# excursion (examples/campaign_grapple/histogram.gp, gnuplot).
#
#   examples/campaign_leo/run.sh [BUILD_DIR [OUTDIR [JOBS]]]
#
# BUILD_DIR holds tools/msd-mc and tools/msd-mc-merge (default: build); OUTDIR (default
# campaign_leo) receives the shards, campaign.csv, summary.txt and campaign_leo.png; JOBS
# defaults to the number of cores. About 0.12 s of CPU per run: 500 runs take about a minute
# on one core. Fewer runs: RUNS=0:50 for a quick look.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
out=${2:-campaign_leo}
jobs=${3:-}
if [ -z "$jobs" ]; then
    if [ -n "$(command -v nproc)" ]; then jobs=$(nproc); else jobs=1; fi
fi
model=$here/../../models/free_floating_7dof.urdf
scenario=$here/../leo_grapple.scn
mc=$build/tools/msd-mc
sim_opts="--dt 0.005 --t-end 60"
runs_opt=
[ -z "${RUNS:-}" ] || runs_opt="--runs $RUNS"
# shellcheck disable=SC2086 # the options are words
MSD_MC=$mc MSD_MC_MERGE=$build/tools/msd-mc-merge \
    sh "$here/../../tools/msd_mc/run_parallel.sh" -j "$jobs" "$model" "$scenario" \
    "$here/leo.disp" "$out" $sim_opts $runs_opt
# the nominal run (4 deg/s, capture at 10 s) for the picture
printf 'seed 0\nruns 1\n' > "$out/nominal.disp"
# shellcheck disable=SC2086
"$mc" "$model" --scenario "$scenario" --dispersions "$out/nominal.disp" $sim_opts \
    --quiet --out "$out/nominal.csv"
nominal=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "att_max_deg") c = i } NR == 2 { print $c }' "$out/nominal.csv")
gnuplot -e "csv='$out/campaign.csv'" -e "png='$out/campaign_leo.png'" -e "nominal=$nominal" \
    -e "heading='LEO capture (leo_grapple.scn): target tumble rate 2-6 deg/s, capture time 5-15 s (uniform)'" \
    -e "label='worst base attitude excursion over 60 s, wheels holding the base (deg)'" \
    "$here/../campaign_grapple/histogram.gp"
echo "run.sh: nominal worst attitude excursion $nominal deg; histogram $out/campaign_leo.png"
