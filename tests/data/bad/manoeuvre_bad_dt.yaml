# BROKEN ON PURPOSE (tests/test_io.py): manoeuvre_bad_dt
# key: dt_s
# expect: must be > 0
type: turning_circle
rudder_deg: 35
approach:
  distance_L: 5
stop:
  heading_change_deg: 720
  max_duration:
    distance_L: 150
dt_s: 0
