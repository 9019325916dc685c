# 35° starboard turning circle (MSC.137(76)): steady approach at zero rudder, then 35° to starboard,
# run to 720° of heading change so the steady phase can be judged on the last full turn.
type: turning_circle
title: Turning circle, 35 deg starboard
rudder_deg: 35            # positive = starboard turn
approach:
  distance_L: 5           # straight run of 5 ship lengths at zero rudder before the order
stop:
  heading_change_deg: 720
  max_duration:
    distance_L: 150       # time limit after the order: 150 L/U0
