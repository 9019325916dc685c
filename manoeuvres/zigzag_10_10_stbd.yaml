# 10/10 zig-zag, first execute to starboard (MSC.137(76) 5.3.3; ITTC 7.5-04-02-01).
# Executes when the heading deviates 10° from the original heading (the heading at the first execute).
type: zigzag
title: Zig-zag 10/10, first to starboard
rudder_deg: 10          # first execute; its sign is the first side (positive = starboard)
heading_deg: 10          # trigger deviation from the original heading
approach:
  distance_L: 5
stop:
  executes: 5             # five executes: four overshoots
  max_duration:
    distance_L: 150
