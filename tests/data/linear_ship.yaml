# FIXTURE: a linear ship — the Mariner's mass, added mass and linear sway-yaw derivatives only (no
# nonlinear terms, no propeller asymmetry, surge held by Xu alone), for comparison with the linear
# state-space solution (tests/test_manoeuvres.py).
title: Linear sway-yaw ship (Mariner linear derivatives; test fixture)
particulars:
  L_pp_m: 160.93
  rho_kg_m3: 1025.0
  U0_m_s: 7.7175
mass:
  basis: L2
  m_nd: 798.0e-5
  x_G_nd: -0.023
  I_z_nd: 39.2e-5
  inertia_about: midship
steering_gear:
  max_angle_deg: 40.0
  max_rate_deg_s: 5.0
  time_constant_s: 1.0
hull:
  basis: L2
  factorials: absorbed
  rigid_body: in_coefficients
  rudder_sign: positive_to_port
  derivatives:
    Xudot: -42.0e-5
    Xu: -184.0e-5
    Yvdot: -748.0e-5
    Yrdot: -9.354e-5
    Nvdot: 4.646e-5
    Nrdot: -43.8e-5
    Yv: -1160.0e-5
    Yr: -499.0e-5
    Nv: -264.0e-5
    Nr: -166.0e-5
    Yd: 278.0e-5
    Nd: -139.0e-5
