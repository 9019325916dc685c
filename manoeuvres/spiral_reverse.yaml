# Reverse spiral (Bech): each run holds a commanded yaw rate r' = rL/U0 with a proportional rudder controller;
# the mean rudder angle and yaw rate at the end make one point. The runs are one batch.
type: reverse_spiral
title: Reverse spiral, r' from -0.4 to 0.4
yaw_rate_nd: [-0.4, -0.3, -0.2, -0.15, -0.1, -0.06, -0.03, -0.01, 0.0, 0.01, 0.03, 0.06, 0.1, 0.15, 0.2, 0.3, 0.4]
gain: 3.0                  # delta_c = gain * (r'_cmd - r') [rad]
hold: {distance_L: 60}
window: {distance_L: 10}
