# Initial turning ability (MSC.137(76) 5.3.2): 10° rudder to each side (one batch), figures when the heading
# has changed 10° from the heading at the order.
type: initial_turning
title: Initial turning, 10 deg rudder, both sides
rudder_deg: [10, -10]
approach:
  distance_L: 5
stop:
  heading_change_deg: 10
  max_duration:
    distance_L: 30
