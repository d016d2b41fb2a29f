# nutation_damper.gp - gnuplot -e "csv='nutation_damper.csv'" -e "png='nutation_damper.png'" nutation_damper.gp
set terminal pngcairo size 1000,800 font ",10"
set output png
set termoption noenhanced
set datafile separator ","
set key autotitle columnhead inside top right font ",8" spacing 0.8
set multiplot layout 3,1 title "NEWEUL satellite (major-axis spin 2 rad/s) with a pendulum nutation damper: nutation decay"
set ylabel "nutation angle (deg)"
set logscale y
plot csv using 1:2 with lines lw 2 title "simulation (msd_step, RK4 10 ms)", \
     csv using 1:3 with lines dt 2 lw 2 title "slowest mode of msd_second_order_form"
unset logscale y
set ylabel "base rate (rad/s)"
plot csv using 1:4 with lines, csv using 1:5 with lines
set ylabel "hinge angle DEL (deg)"
set xlabel "t (s)"
plot csv using 1:6 with lines
unset multiplot
