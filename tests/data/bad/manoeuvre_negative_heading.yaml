# BROKEN ON PURPOSE (tests/test_io.py): manoeuvre_negative_heading
# key: stop.heading_change_deg
# expect: must be > 0
type: turning_circle
rudder_deg: 35
approach:
  distance_L: 5
stop:
  heading_change_deg: -90
  max_duration:
    distance_L: 150
