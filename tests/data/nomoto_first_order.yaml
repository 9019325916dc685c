# FIXTURE: a first-order Nomoto ship (T r' + r = K delta), for the closed-form check of seed 000 slides 23-26.
title: First-order Nomoto test ship
particulars:
  L_pp_m: 100.0
  U0_m_s: 5.0
steering_gear:
  max_angle_deg: 35.0
  max_rate_deg_s: 2.0       # a 10 deg order ramps over t0 = 5 s
  time_constant_s: null
nomoto:
  order: 1
  K_per_s: 0.08
  T_s: 12.0
