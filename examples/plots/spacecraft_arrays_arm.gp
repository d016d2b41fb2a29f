# spacecraft_arrays_arm.gp - gnuplot -e "csv='spacecraft_arrays_arm.csv'" -e "png='spacecraft_arrays_arm.png'" spacecraft_arrays_arm.gp
set terminal pngcairo size 1000,1200 font ",10"
set output png
set termoption noenhanced
set datafile separator ","
set key autotitle columnhead inside top right font ",8" spacing 0.8
set multiplot layout 5,1 title "Nadir-pointing bus (500 km) with sun-tracking arrays, an antenna gimbal on a ground station and a 7-joint arm: one tree of 11 links, no attitude control"
set ylabel "bus attitude error (deg)"
plot csv using 1:2 with lines lw 2 title "arm moving", csv using 1:3 with lines lw 2 title "arm still"
set ylabel "antenna pointing error (deg)"
plot csv using 1:4 with lines lw 2 title "arm moving", csv using 1:5 with lines lw 2 title "arm still"
set ylabel "drive angles (deg)"
plot csv using 1:6 with lines title "wing drives (both)", \
     csv using 1:7 with lines lw 2 title "gimbal outer (x)", csv using 1:9 with lines dt 2 title "outer command", \
     csv using 1:8 with lines lw 2 title "gimbal inner (y)", csv using 1:10 with lines dt 2 title "inner command"
set ylabel "arm joint angle (rad)"
plot for [k=11:17] csv using 1:k with lines
set ylabel "|L(t) - L(0)| / |L(0)|"
set xlabel "t (s)"
set logscale y
set format y "%.0e"
plot csv using 1:18 with lines title "arm moving (momentum of the bodies' motion)", csv using 1:19 with lines title "arm still"
unset multiplot
