# histogram.gp - the worst base attitude excursion of a campaign (msd-mc summary CSV), ok runs:
#   gnuplot -e "csv='campaign.csv'" -e "png='campaign_grapple.png'" histogram.gp
# optional: -e "metric='att_max_deg'" -e "label='...'" -e "heading='...'" -e "nominal=21.3"
if (!exists("metric")) metric = "att_max_deg"
if (!exists("label")) label = "worst base attitude excursion over the run (deg)"
if (!exists("heading")) heading = "grapple_13 campaign"
set terminal pngcairo size 900,560 font ",11"
set output png
set datafile separator ","
set datafile columnheaders
okval(dummy) = strcol("status") eq "ok" ? column(metric) : NaN
stats csv using (okval(0)) name "A" nooutput
nbins = 40
width = (A_max - A_min) / nbins
width = width > 0 ? width : 1
bin(x) = A_min + width * (floor((x - A_min) / width) + 0.5)
set title sprintf("%s\n%d ok runs: mean %.3f, std %.3f, min %.3f, median %.3f, max %.3f", \
    heading, A_records, A_mean, A_ssd, A_min, A_median, A_max) noenhanced
set xlabel label noenhanced
set ylabel "runs per bin"
set style fill solid 0.6 border -1
set boxwidth width * 0.95
set key top right
set yrange [0:*]
set offsets 0, 0, graph 0.18, 0
set arrow 1 from A_mean, graph 0 to A_mean, graph 0.9 nohead dt 2 lw 2 lc rgb "black" front
set label 1 sprintf("mean %.3f", A_mean) at A_mean, graph 0.93 center front
if (exists("nominal")) {
    set arrow 2 from nominal, graph 0 to nominal, graph 0.82 nohead lw 2 lc rgb "#c03020" front
    set label 2 sprintf("nominal run %.3f", nominal) at nominal, graph 0.85 right \
        tc rgb "#c03020" front
}
plot csv using (bin(okval(0))):(1.0) smooth frequency with boxes lc rgb "#3070b0" notitle
