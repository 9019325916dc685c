# Pull-out (ITTC 7.5-04-02-01): steady turn with 20° rudder to each side (one batch), then rudder to midship;
# a course-stable ship's yaw rate decays to zero from both sides.
type: pull_out
title: Pull-out from 20 deg turns, both sides
rudder_deg: [20, -20]
approach:
  distance_L: 2
turn:
  distance_L: 40
after:
  distance_L: 80
