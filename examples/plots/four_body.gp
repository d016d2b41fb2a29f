# four_body.gp - gnuplot -e "csv='four_body.csv'" -e "png='four_body.png'" four_body.gp
set terminal pngcairo size 1000,700 font ",10"
set output png
set termoption noenhanced
set datafile separator ","
set key autotitle columnhead inside top right font ",8" spacing 0.8
set multiplot layout 3,1 title "Four-body validation case: base plus three servo-driven links, 1000 s"
set ylabel "base rate (rad/s)"
plot csv using 1:2 with lines, "" using 1:3 with lines, "" using 1:4 with lines
set ylabel "joint rate (rad/s)"
plot csv using 1:8 with lines, "" using 1:9 with lines, "" using 1:10 with lines
set ylabel "kinetic energy (J)"
set xlabel "t (s)"
plot csv using 1:11 with lines lw 2
unset multiplot
