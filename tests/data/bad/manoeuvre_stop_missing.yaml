# BROKEN ON PURPOSE (tests/test_io.py): manoeuvre_stop_missing
# key: stop
# expect: is required
type: turning_circle
rudder_deg: 35
approach:
  distance_L: 5
