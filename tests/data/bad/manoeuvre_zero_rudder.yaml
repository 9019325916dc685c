# BROKEN ON PURPOSE (tests/test_io.py): manoeuvre_zero_rudder
# key: rudder_deg
# expect: non-zero rudder
type: turning_circle
rudder_deg: 0
approach:
  distance_L: 5
stop:
  heading_change_deg: 720
  max_duration:
    distance_L: 150
