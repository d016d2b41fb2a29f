# free_floating_7dof.gp - gnuplot -e "csv='free_floating_7dof.csv'" -e "png='free_floating_7dof.png'" free_floating_7dof.gp
set terminal pngcairo size 1000,800 font ",10"
set output png
set termoption noenhanced
set datafile separator ","
set key autotitle columnhead inside top right font ",8" spacing 0.8
set multiplot layout 3,1 title "Free-floating 7-joint arm: a move, then a closed loop in joint space back to the start"
set ylabel "joint angle (rad)"
plot for [k=7:13] csv using 1:k with lines
set ylabel "base attitude change (deg)"
set key top left
plot csv using 1:2 with lines lw 2 title "angle from the initial attitude (does not return)"
set ylabel "inertial momentum"
set xlabel "t (s)"
plot for [k=14:19] csv using 1:k with lines
unset multiplot
