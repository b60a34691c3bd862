# Normal error against frame time (GPU drained; timer queries under-report on llvmpipe), from the two sweeps run.sh writes (run in results/).
# Panels: height scale 16 / 256 (rows) x interior / border band (columns). Points: mean angular
# error; bars: up to the max. Colour: method; filled circle: fragment stage, open: vertex.
set datafile separator ','
set datafile columnheaders
set terminal pngcairo size 1400,1000 noenhanced font 'sans,9'
set output 'normal_error.png'
set logscale y
set grid
set format y '%g'
set xlabel 'frame ms, GPU drained (median of 5; timer queries under-report on llvmpipe)'
set ylabel 'angular error, degrees (point: mean; bar: max)'
set key off
colour(m) = (m eq 'cross_products' || m eq 'seed') ? 0xd03020 : m eq 'central' ? 0x3060a0 : m eq 'central_clamp' ? 0x30a050 : 0x808080
ptype(s) = s eq 'fragment' ? 7 : 6
lab(m, b, s, r) = (m eq 'analytic' ? 'analytic ' : m . ' ' . b . 'b ') . s[1:4] . ' ' . r
M = 'terrain.normal_method'; B = 'terrain.analytic_bits'; S = 'terrain.normal_stage'; R = 'terrain.mesh_resolution'; T = 'frame_ms_median'
set multiplot layout 2,2 title 'Terrain normals against the analytic field v = 0.5 + 0.3 sin(2pi(0.8u+0.1)) cos(2pi 0.6w), 513^2 texels, world 64, 1024^2 plan view'
do for [scale in '16 256'] {
    do for [part in 'interior border'] {
        set title sprintf('height scale %s, %s', scale, part)
        f = 'scale' . scale . '.csv'
        mean = 'angle_' . part . '_mean_deg'; max = 'angle_' . part . '_max_deg'
        # The reference row (error 0) cannot sit on a log axis: every other row is plotted.
        plot f using (column(T)):(column(mean) > 0 ? column(mean) : 1/0):(column(mean)):(column(max)): \
                 (colour(strcol(M))) with yerrorbars lc rgb variable pt 7 ps 0, \
             f using (column(T)):(column(mean) > 0 ? column(mean) : 1/0):(ptype(strcol(S))):(colour(strcol(M))) \
                 with points pt variable ps 1.6 lc rgb variable, \
             f using (column(T)):(column(mean) > 0 ? column(mean) : 1/0):(lab(strcol(M), strcol(B), strcol(S), strcol(R))) \
                 with labels left offset char 0.8,char 0.4 font ',7'
    }
}
unset multiplot
