image: navmap.pgm
mode: trinary
resolution: 0.5
origin: [-28, -28, 0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
