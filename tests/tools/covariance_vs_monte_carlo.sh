#!/bin/sh
# covariance_vs_monte_carlo.sh - examples/covariance_propagation.c's linear covariance of the
# base attitude, joint angles, joint rates and base rate after the manoeuvre of
# examples/covariance/ against the sample covariance of a 2000-run msd-mc campaign of the same
# scenario and dispersions (tests/tools/covariance_compare.py: every standard deviation within
# 5 standard errors, every correlation within 5 / sqrt(N)); and the example's nominal run is
# msd-mc's run with every draw zero, bit for bit.
# Arguments: COVARIANCE_PROPAGATION MSD_MC PYTHON SOURCE_DIR WORK_DIR (everything is written
# in WORK_DIR). Exit 77 (ctest: skipped) when PYTHON has no numpy.
set -eu
cov=$1 mc=$2 py=$3 src=$4 work=$5
rm -rf "$work"
mkdir -p "$work"
cd "$work"
if ! "$py" -c "import numpy" > numpy_check.txt 2>&1; then
    echo "$py has no numpy (apt-get install python3-numpy): skipped"
    exit 77
fi
model=$src/models/four_body.urdf
scn=$src/examples/covariance/manoeuvre.scn
disp=$src/examples/covariance/initial.disp
run="--dt 0.01 --t-end 15 --integrator rk4"
# shellcheck disable=SC2086
"$cov" "$model" --scenario "$scn" --dispersions "$disp" $run --out linear.txt > linear_report.txt
# shellcheck disable=SC2086
"$mc" "$model" --scenario "$scn" --dispersions "$disp" $run --quiet --out campaign.csv
# the nominal run: the same dispersion lines with sigma 0 (every draw 0)
sed 's/normal 0 [0-9.eE+-]*/normal 0 0/' "$disp" > zero.disp
# shellcheck disable=SC2086
"$mc" "$model" --scenario "$scn" --dispersions zero.disp $run --runs 0 --quiet --out nominal.csv
cat linear_report.txt
"$py" "$src/tests/tools/covariance_compare.py" linear.txt campaign.csv nominal.csv
