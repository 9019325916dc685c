# BROKEN ON PURPOSE (tests/test_io.py): manoeuvre_rudder_too_large
# key: rudder_deg
# expect: within ±90 deg
type: turning_circle
rudder_deg: 135
approach:
  distance_L: 5
stop:
  heading_change_deg: 720
  max_duration:
    distance_L: 150
