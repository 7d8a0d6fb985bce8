# ROS map_server metadata for small.pgm
image: small.pgm
resolution: 0.5
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
