#!/bin/sh
# run_parallel.sh - an msd-mc campaign on every local core with GNU parallel, then merged.
#
#   run_parallel.sh [-j JOBS] [-s SHARDS] MODEL.urdf SCENARIO DISPERSIONS OUTDIR [msd-mc options]
#
# Splits the campaign (the 'runs N' of DISPERSIONS, or --runs A:B among the options) into
# SHARDS shards (default 4 per job, so that a slow shard does not hold the others up), runs
# them JOBS at a time (default: the number of cores) as
#     msd-mc MODEL --scenario SCENARIO --dispersions DISPERSIONS --shard I/SHARDS
#            --out OUTDIR/shard_I.csv [msd-mc options]
# and merges them with msd-mc-merge into OUTDIR/campaign.csv, its statistics in
# OUTDIR/summary.txt (also printed). GNU parallel's job log is OUTDIR/joblog.txt: after an
# interruption, the same command with RESUME=1 runs only the shards that did not finish.
# Old OUTDIR/shard_*.csv files are removed first (unless RESUME=1). The programs are msd-mc and
# msd-mc-merge from PATH, or $MSD_MC and $MSD_MC_MERGE. Exit status: msd-mc's (2 for bad
# input), GNU parallel's (the number of failed shards), or msd-mc-merge's.
set -eu

usage() {
    echo "usage: run_parallel.sh [-j JOBS] [-s SHARDS] MODEL.urdf SCENARIO DISPERSIONS OUTDIR [msd-mc options]" >&2
    exit 2
}

if [ -n "$(command -v nproc)" ]; then
    jobs=$(nproc)
elif [ -n "$(command -v getconf)" ]; then
    jobs=$(getconf _NPROCESSORS_ONLN)
else
    jobs=1
fi
shards=
while getopts j:s: opt; do
    case $opt in
    j) jobs=$OPTARG ;;
    s) shards=$OPTARG ;;
    *) usage ;;
    esac
done
shift $((OPTIND - 1))
[ $# -ge 4 ] || usage
model=$1 scenario=$2 dispersions=$3 outdir=$4
shift 4
case $jobs in '' | *[!0-9]* | 0) echo "run_parallel.sh: -j needs a positive integer" >&2; exit 2 ;; esac
[ -n "$shards" ] || shards=$((4 * jobs))
case $shards in '' | *[!0-9]* | 0) echo "run_parallel.sh: -s needs a positive integer" >&2; exit 2 ;; esac
mc=${MSD_MC:-msd-mc}
merge=${MSD_MC_MERGE:-msd-mc-merge}
[ -n "$(command -v parallel)" ] || { echo "run_parallel.sh: GNU parallel is not installed (Debian: apt-get install parallel)" >&2; exit 2; }

# bad input fails once here, not once per shard: the design of run 0, kept in a variable
# (nothing is written)
design=$("$mc" "$model" --scenario "$scenario" --dispersions "$dispersions" "$@" --sample-only \
    --quiet --runs 0 --out -)
[ -n "$design" ]

mkdir -p "$outdir"
resume=
if [ "${RESUME:-0}" = 1 ]; then
    resume=--resume-failed
else
    rm -f "$outdir"/shard_*.csv "$outdir/joblog.txt"
fi
start=$(date +%s)
seq 0 $((shards - 1)) | parallel --will-cite -q -j "$jobs" --halt soon,fail=1 \
    --joblog "$outdir/joblog.txt" $resume \
    "$mc" "$model" --scenario "$scenario" --dispersions "$dispersions" --shard "{}/$shards" \
    --out "$outdir/shard_{}.csv" --quiet "$@"
end=$(date +%s)
# the statistics replace the old summary only when the merge succeeded
"$merge" -o "$outdir/campaign.csv" "$outdir"/shard_*.csv > "$outdir/summary.txt.tmp" ||
    { st=$?; rm -f "$outdir/summary.txt.tmp"; exit $st; }
mv -f "$outdir/summary.txt.tmp" "$outdir/summary.txt"
cat "$outdir/summary.txt"
echo "run_parallel.sh: $shards shards on $jobs jobs in $((end - start)) s; table $outdir/campaign.csv"
