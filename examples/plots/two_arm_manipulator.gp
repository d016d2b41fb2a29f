# two_arm_manipulator.gp - gnuplot -e "csv='two_arm_manipulator.csv'" -e "png='two_arm_manipulator.png'" two_arm_manipulator.gp
set terminal pngcairo size 1000,1200 font ",10"
set output png
set termoption noenhanced
set datafile separator ","
set key autotitle columnhead inside top right font ",8" spacing 0.8
set multiplot layout 5,1 title "Grapple arm (joints 1-6) carrying a body (7) with two 7-joint arms: A (8-14) holds a 150 kg payload, B (15-21) moves"
set ylabel "base attitude (deg)"
plot csv using 1:2 with lines lw 2 title "attitude disturbance"
set ylabel "arm B joint angle (rad)"
plot for [k=6:12] csv using 1:k with lines
set ylabel "torque, grapple arm and body (N m)"
plot for [k=13:19] csv using 1:k with lines
set ylabel "torque, arm A (N m)"
plot for [k=20:26] csv using 1:k with lines
set ylabel "torque, arm B (N m)"
set xlabel "t (s)"
plot for [k=27:33] csv using 1:k with lines
unset multiplot
