#!/bin/sh
# msd_mc_slurm.sh - tools/msd_mc/campaign.sbatch without Slurm: the array-task to shard
# mapping under fake SLURM_* variables (0- and 1-based arrays, refused steps and lists), then
# every task of a 4-task array run for real: the merged shards equal one serial campaign.
# Arguments: MSD_MC MSD_MC_MERGE SOURCE_DIR WORK_DIR.
set -eu
mc=$1 merge=$2 src=$3 work=$4
script=$src/tools/msd_mc/campaign.sbatch
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail() { echo "FAILED: $*"; exit 1; }

shard_of() { # ID COUNT MIN MAX [STEP]
    env -u SLURM_ARRAY_TASK_STEP SLURM_ARRAY_TASK_ID=$1 SLURM_ARRAY_TASK_COUNT=$2 \
        SLURM_ARRAY_TASK_MIN=$3 SLURM_ARRAY_TASK_MAX=$4 ${5:+SLURM_ARRAY_TASK_STEP=$5} \
        MSD_MC_PRINT_SHARD=1 sh "$script"
}
# --array=0-31: task i is shard i/32; --array=1-32 (and 100-131): task i is shard i-min
for base in 0 1 100; do
    seen=
    i=0
    while [ $i -lt 32 ]; do
        s=$(shard_of $((base + i)) 32 $base $((base + 31)))
        [ "$s" = "$i/32" ] || fail "--array=$base-$((base + 31)): task $((base + i)) gave '$s'"
        seen="$seen $s"
        i=$((i + 1))
    done
    [ "$(echo $seen | tr ' ' '\n' | sort -u | wc -l)" -eq 32 ] || fail "shards not distinct"
done
[ "$(shard_of 5 8 0 7 1)" = "5/8" ] || fail "explicit step 1"
# a step or a list would leave runs out: refused
shard_of 2 16 0 30 2 2> err.txt && fail "--array=0-30:2 accepted"
grep -q "one contiguous range" err.txt || fail "message: $(cat err.txt)"
shard_of 7 3 0 7 2> err.txt && fail "--array=0,3,7 accepted"
# not in an array job
env -u SLURM_ARRAY_TASK_ID -u SLURM_ARRAY_TASK_COUNT sh "$script" 2> err.txt && fail "ran outside an array"
grep -q "not a Slurm array task" err.txt || fail "message: $(cat err.txt)"
echo "task -> shard mapping ok (0-, 1- and 100-based arrays; steps and lists refused)"

# a 4-task array for real
cat > base.scn <<'SCN'
angular_velocity 0 0 0.01
control natural 0.6 1.0
control point 0.5 move 0.2 0.2 0.2
SCN
cat > disp.txt <<'DISP'
seed 99
runs 18
mass.* rel uniform -0.05 0.05
control.zeta.* rel uniform -0.1 0.1
DISP
model=$src/models/four_body.urdf
"$mc" "$model" --scenario base.scn --dispersions disp.txt --t-end 1 --quiet --out serial.csv
for task in 1 2 3 4; do
    SLURM_ARRAY_TASK_ID=$task SLURM_ARRAY_TASK_COUNT=4 SLURM_ARRAY_TASK_MIN=1 \
        SLURM_ARRAY_TASK_MAX=4 SLURM_ARRAY_TASK_STEP=1 MSD_MC=$mc \
        sh "$script" "$model" base.scn disp.txt out --t-end 1
done
[ "$(ls out/shard_*.csv | wc -l)" -eq 4 ] || fail "shard files: $(ls out)"
"$merge" --runs 0:18 -o out/campaign.csv out/shard_*.csv > summary.txt
cmp out/campaign.csv serial.csv || fail "merged array != serial"
echo "4-task array (--array=1-4) merged equals the serial campaign"
