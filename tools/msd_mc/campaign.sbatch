#!/bin/sh
# campaign.sbatch - an msd-mc campaign as a Slurm job array: array task I of N runs shard I/N.
#
#   jid=$(sbatch --parsable --array=0-31 campaign.sbatch MODEL.urdf SCENARIO DISPERSIONS OUTDIR [msd-mc options])
#   sbatch --dependency=afterok:$jid --wrap "msd-mc-merge -o OUTDIR/campaign.csv OUTDIR/shard_*.csv > OUTDIR/summary.txt"
#
# The shard comes from Slurm's array variables: I = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN,
# N = SLURM_ARRAY_TASK_COUNT, so --array=0-31 and --array=1-32 both give shards 0/32 .. 31/32,
# and a throttle (--array=0-31%8) is fine. The array must be one contiguous range: a step
# (0-31:2) or a list (0,3,7) would leave runs out, and is refused. Task I writes
# OUTDIR/shard_I.csv (atomically: a task that fails or is killed leaves no file; resubmit
# its index with --array=I). The programs are msd-mc from PATH, or $MSD_MC.
# MSD_MC_PRINT_SHARD=1 prints "I/N" and exits (to check the mapping without Slurm).
#SBATCH --job-name=msd-mc
#SBATCH --array=0-31
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=msd-mc_%A_%a.log
set -eu

die() {
    echo "campaign.sbatch: $*" >&2
    exit 2
}

id=${SLURM_ARRAY_TASK_ID:-}
count=${SLURM_ARRAY_TASK_COUNT:-}
[ -n "$id" ] && [ -n "$count" ] ||
    die "not a Slurm array task (SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT unset): submit with sbatch --array=0-N-1"
min=${SLURM_ARRAY_TASK_MIN:-0}
max=${SLURM_ARRAY_TASK_MAX:-$((min + count - 1))}
step=${SLURM_ARRAY_TASK_STEP:-1}
for v in "$id" "$count" "$min" "$max" "$step"; do
    case $v in '' | *[!0-9]*) die "malformed Slurm array variable '$v'" ;; esac
done
[ "$step" -eq 1 ] && [ $((max - min + 1)) -eq "$count" ] ||
    die "the array must be one contiguous range such as --array=0-$((count - 1)) (got min $min, max $max, step $step, count $count)"
[ "$id" -ge "$min" ] && [ "$id" -le "$max" ] || die "task $id is outside $min..$max"
shard=$((id - min))
n=$count

if [ "${MSD_MC_PRINT_SHARD:-0}" = 1 ]; then
    echo "$shard/$n"
    exit 0
fi
[ $# -ge 4 ] || die "usage: sbatch --array=0-N-1 campaign.sbatch MODEL.urdf SCENARIO DISPERSIONS OUTDIR [msd-mc options]"
model=$1 scenario=$2 dispersions=$3 outdir=$4
shift 4
mkdir -p "$outdir"
exec "${MSD_MC:-msd-mc}" "$model" --scenario "$scenario" --dispersions "$dispersions" \
    --shard "$shard/$n" --out "$outdir/shard_$shard.csv" --quiet "$@"
