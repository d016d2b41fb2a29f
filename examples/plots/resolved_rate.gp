# resolved_rate.gp - gnuplot -e "csv='resolved_rate.csv'" -e "png='resolved_rate.png'" resolved_rate.gp
# The CSV holds two runs, column 1 = Jg (law with the generalised Jacobian) or J (fixed-base).
set terminal pngcairo size 1000,1000 font ",10"
set output png
set termoption noenhanced
set datafile separator ","
set key inside top right font ",8" spacing 0.8
jg(c) = strcol(1) eq "Jg" ? column(c) : 1/0
j(c) = strcol(1) eq "J" ? column(c) : 1/0
set multiplot layout 4,1 title "Resolved-rate control of a free-floating 7-joint arm: a 0.8 m straight line in 20 s, base floating (K_p = 1 1/s)"
set ylabel "path error (mm)"
set logscale y
set format y "%g"
set yrange [1e-4:100]
plot csv using 2:(jg(9)) with lines lw 2 title "J_g: distance from the segment", \
     csv using 2:(j(9)) with lines lw 2 title "J (fixed-base Jacobian): distance from the segment"
unset logscale y
set ylabel "base attitude (deg)"
set yrange [-6:9]
set key top left
plot csv using 2:(jg(12)) with lines lw 2 title "J_g: angle from the start", \
     csv using 2:(jg(13)) with lines title "J_g: rotation vector x", \
     csv using 2:(jg(14)) with lines title "J_g: rotation vector y", \
     csv using 2:(jg(15)) with lines title "J_g: rotation vector z", \
     csv using 2:(j(12)) with lines dt 2 lw 2 title "J: angle from the start"
set yrange [*:*]
set ylabel "commanded joint rate (rad/s)"
set key top right
plot for [k=22:28] csv using 2:(jg(k)) with lines title sprintf("J_g: thetadot_c_%d", k - 21)
set ylabel "sigma_min(J_g)"
set xlabel "t (s)"
set yrange [0:0.4]
plot csv using 2:(jg(20)) with lines lw 2 title "smallest singular value of J_g", \
     0.05 with lines dt 2 title "damped least squares below this"
unset multiplot
