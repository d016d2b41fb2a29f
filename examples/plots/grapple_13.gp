# grapple_13.gp - gnuplot -e "csv='grapple_13.csv'" -e "png='grapple_13.png'" grapple_13.gp
set terminal pngcairo size 1000,900 font ",10"
set output png
set termoption noenhanced
set datafile separator ","
set key autotitle columnhead inside top right font ",8" spacing 0.8
set multiplot layout 3,1 title "Grapple arm (joints 1-6) carrying a dexterous arm (7-13): scripted joint-space manoeuvre"
set ylabel "joint angle (rad)"
plot for [k=2:14] csv using 1:k with lines
set ylabel "control torque (N m)"
plot for [k=15:27] csv using 1:k with lines
set ylabel "base attitude (deg)"
set xlabel "t (s)"
plot csv using 1:28 with lines lw 2 title "attitude disturbance"
unset multiplot
