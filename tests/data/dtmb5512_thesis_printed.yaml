# FIXTURE, not a ship: DTMB 5512 CFD hull with the rudder derivatives exactly as printed in the seed thesis
# Table 4.12 (explicit factorials, LT basis), no rudder component, no cross-flow drag. shared/data/dtmb5512.md
# explains why this set cannot drive a simulation; `shipsim check` must report each problem and
# `shipsim run` must end as diverged (exit 3).
title: DTMB 5512 with the seed thesis's printed rudder derivatives (test fixture)
particulars:
  L_pp_m: 3.048
  B_m: 0.409
  T_m: 0.132
  displacement_m3: 0.0826
  rho_kg_m3: 997.561
  U0_m_s: 1.531
  scale_ratio: 46.588
mass:
  m_kg: 82.40
  x_G_m: -0.0157
  k_zz_m: 0.762
  inertia_about: cg
rudder_geometry:            # for the lint only: the twin spade rudders whose force the printed Yd' claims
  area_m2: 0.014190         # 2 x 15.4 m^2 full scale [S] / 46.588^2 (A_R/(L T) = 0.035269, shared/data/dtmb5512.md)
  aspect_ratio: 1.257       # span 4.4 m [S]

steering_gear:
  max_angle_deg: 35.0
  max_rate_deg_s: 61.4
  time_constant_s: null
hull:
  basis: LT
  factorials: explicit
  rigid_body: added_by_engine
  rudder_sign: positive_to_starboard
  derivatives:
    Xu: -0.068
    Xvv: -0.1688
    Yv: -0.3970
    Yvvv: -2.0947
    Nv: -0.1395
    Nvvv: -0.0777
    Yr: -0.0623
    Nr: -0.0711
    Xudot: -0.0074255
    Yvdot: -0.15776
    Yrdot: -0.00792
    Nvdot: -0.00280
    Nrdot: -0.00895
    # Table 4.12 as printed
    Xd: -0.0320
    Xdd: 0.3548
    Xvd: -1.1106
    Xudd: 10.0370
    Yd: 0.2975
    Ydd: -0.2379
    Yddd: -0.0928
    Yvd: 3.3048
    Yvvd: -12.2940
    Yvdd: -6.7551
    Yud: -3.7854
    Yuddd: -12.5000
    Nd: 0.1416
    Nddd: -0.0303
    Nud: 4.9011
    Nuddd: 34.9550
    Nvvd: 0.1985
    Nvdd: 13.9600
