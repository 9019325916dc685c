# BROKEN ON PURPOSE (tests/test_io.py): manoeuvre_approach_both
# key: approach
# expect: exactly one of 'duration_s'
type: turning_circle
rudder_deg: 35
approach:
  distance_L: 5
  duration_s: 10
stop:
  heading_change_deg: 720
  max_duration:
    distance_L: 150
