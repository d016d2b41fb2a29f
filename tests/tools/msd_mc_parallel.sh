#!/bin/sh
# msd_mc_parallel.sh - tools/msd_mc/run_parallel.sh for real with GNU parallel (2 jobs,
# 6 shards): the merged table equals one serial msd-mc campaign byte for byte.
# Arguments: MSD_MC MSD_MC_MERGE SOURCE_DIR WORK_DIR. Exit 77 (ctest: skipped) without GNU
# parallel.
set -eu
mc=$1 merge=$2 src=$3 work=$4
rm -rf "$work"
mkdir -p "$work"
cd "$work"
if [ -z "$(command -v parallel)" ] || ! parallel --version 2> parallel_version.err | grep -q "GNU parallel"; then
    echo "GNU parallel is not installed (apt-get install parallel): skipped"
    exit 77
fi
cat > base.scn <<'SCN'
angular_velocity 0.01 -0.02 0.005
control natural 0.8 0.9
control limits 50 0.2 0.1
control point 0.5 move 0.3 -0.2 0.1 0.4 0 0.2 -0.1
SCN
cat > disp.txt <<'DISP'
seed 7
runs 30
mass.* rel uniform -0.05 0.05
control.wn.* rel uniform -0.1 0.1
angular_velocity.* add normal 0 0.001
DISP
model=$src/models/free_floating_7dof.urdf
"$mc" "$model" --scenario base.scn --dispersions disp.txt --t-end 2 --quiet --out serial.csv
# msd-mc through a wrapper that logs its arguments: the script must never name a device
# (it used to name the null device as its output, which as root replaced the machine's node)
cat > msd-mc-logged <<'WRAP'
#!/bin/sh
printf '%s\n' "$*" >> "$MSD_MC_ARGS_LOG"
exec "$MSD_MC_REAL" "$@"
WRAP
export MSD_MC_ARGS_LOG="$work/msd-mc-args.log" MSD_MC_REAL="$mc"
chmod +x msd-mc-logged
MSD_MC=$work/msd-mc-logged MSD_MC_MERGE=$merge sh "$src/tools/msd_mc/run_parallel.sh" -j 2 -s 6 \
    "$model" base.scn disp.txt out --t-end 2 > parallel.txt
if grep -q "/dev/" msd-mc-args.log; then
    echo "run_parallel.sh passed a device to msd-mc:"; grep "/dev/" msd-mc-args.log; exit 1
fi
[ "$(grep -c -e "--shard" msd-mc-args.log)" -eq 6 ]
cmp out/campaign.csv serial.csv
[ "$(ls out/shard_*.csv | wc -l)" -eq 6 ]
grep -q "30 runs from 6 files, runs 0..29, none missing; status: 30 ok" out/summary.txt
grep -q "^att_max_deg" out/summary.txt
# bad input fails once, with the file and line
printf 'seed 1\nmass.99 rel uniform 0 1\n' > bad.txt
if MSD_MC=$mc MSD_MC_MERGE=$merge sh "$src/tools/msd_mc/run_parallel.sh" -j 2 "$model" base.scn bad.txt out2 2> err.txt; then
    echo "bad input was accepted"; exit 1
fi
grep -q "bad.txt:2: 'mass.99'" err.txt
echo "GNU parallel campaign (2 jobs, 6 shards) equals the serial one"
