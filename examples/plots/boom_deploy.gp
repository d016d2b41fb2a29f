# boom_deploy.gp - gnuplot -e "csv='boom_deploy.csv'" -e "png='boom_deploy.png'" boom_deploy.gp
set terminal pngcairo size 1000,1000 font ",10"
set output png
set termoption noenhanced
set datafile separator ","
set key autotitle columnhead inside top right font ",8" spacing 0.8
set multiplot layout 4,1 title "Spinning spacecraft (600 kg, 1 rad/s) deploying two 20 kg booms on prismatic joints by 3 m"
set ylabel "boom length (m)"
set key bottom right
plot csv using 1:2 with lines lw 2 title "boom 1 (boom 2 alike)", csv using 1:5 with lines dt 2 title "deployer reference"
set key top right
set ylabel "spin rate (rad/s)"
plot csv using 1:6 with lines lw 3 title "simulation", csv using 1:7 with lines dt 2 lw 2 title "closed form H / I(theta)"
set ylabel "|w - H/I| / w_0"
set logscale y
set format y "%.0e"
set yrange [1e-17:1e-14]
plot csv using 1:($8 > 0 ? $8 : 1/0) with points pt 7 ps 0.3 title "difference (zero where not shown)"
unset logscale y
set format y "%g"
set autoscale y
set ylabel "deployer force (N)"
set xlabel "t (s)"
plot csv using 1:10 with lines lw 2 title "on boom 1 (holds it against the centrifugal pull)"
unset multiplot
