# leo_grapple.gp - gnuplot -e "csv='leo_grapple.csv'" -e "png='leo_grapple.png'" leo_grapple.gp
set terminal pngcairo size 1000,1000 font ",10"
set output png
set termoption noenhanced
set datafile separator ","
set key autotitle columnhead inside top right font ",8" spacing 0.8
set multiplot layout 4,1 title "LEO grapple (500 km, gravity gradient): capture of a target tumbling at 4 deg/s at t = 10 s"
set ylabel "base attitude (deg)"
plot csv using 1:2 with lines lw 2
set ylabel "wheel speed (rpm)"
plot for [k=3:5] csv using 1:k with lines
set ylabel "joint angle (rad)"
plot for [k=6:12] csv using 1:k with lines
set ylabel "L about c.m. (N m s)"
set xlabel "t (s)"
plot for [k=14:16] csv using 1:k with lines
unset multiplot
