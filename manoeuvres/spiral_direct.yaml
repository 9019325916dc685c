# Direct spiral (Dieudonné, MSC/Circ.1053 appendix): rudder stepped from 25° starboard to 25° port and back,
# each angle held until the yaw rate is steady, starting from the previous state.
type: spiral
title: Direct spiral, 25 deg to 25 deg and back
rudder_deg: [25, 20, 15, 10, 5, 3, 2, 1, 0.5, 0, -0.5, -1, -2, -3, -5, -10, -15, -20, -25,
             -20, -15, -10, -5, -3, -2, -1, -0.5, 0, 0.5, 1, 2, 3, 5, 10, 15, 20, 25]
approach:
  distance_L: 2
steady:
  window: {distance_L: 3}        # r' may change less than tolerance_nd over this window
  tolerance_nd: 0.0005
  min_hold: {distance_L: 10}
  max_hold: {distance_L: 150}
