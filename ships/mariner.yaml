# Mariner class cargo ship — Chislett & Strøm-Tejsen (1965), Hy-5 (the set used in Fossen's MSS).
# Data sheet: shared/data/mariner.md. The numbers are exactly as published; the conventions are declared
# below and applied by the engine (nothing converted by hand).
title: Mariner class cargo ship (Chislett & Strøm-Tejsen 1965)
sources:
  - "Chislett, M.S. & Strøm-Tejsen, J. (1965) Planar motion mechanism tests and full-scale steering and manoeuvring predictions for a Mariner class vessel. Hydro- and Aerodynamics Laboratory, Lyngby, Report Hy-5"
  - "Fossen, T.I., Marine Systems Simulator, mariner.m (same coefficient set)"
notes: >
  Beam, draft and displacement are not part of this data set and are left out (the L2 basis needs none of
  them). Y0, N0 and their u-terms are propeller asymmetry: at zero rudder the ship slowly turns to starboard.

particulars:
  L_pp_m: 160.93
  rho_kg_m3: 1025.0
  U0_m_s: 7.7175          # 15 kn
  ship_type: general

mass:
  basis: L2               # SNAME prime system I: m' = m/(½ρL³), I_z' = I_z/(½ρL⁵)
  m_nd: 798.0e-5
  x_G_nd: -0.023          # x_G = −3.70 m, aft of midship
  I_z_nd: 39.2e-5
  inertia_about: midship

steering_gear:
  max_angle_deg: 40.0
  max_rate_deg_s: 5.0
  time_constant_s: 1.0    # δ̇ = (δ_c − δ)/1 s, clipped to ±5 °/s

hull:
  basis: L2
  factorials: absorbed            # each coefficient multiplies its monomial directly
  rigid_body: in_coefficients     # Xrv = m', Yr = (Yr − m'), Nr = (Nr − m'x_G') … the engine adds none
  rudder_sign: positive_to_port   # Yδ > 0, Nδ < 0 in this set
  asymmetric_terms: [Y0, Y0u, Y0uu, N0, N0u, N0uu]
  derivatives:
    Xudot: -42.0e-5
    Xu: -184.0e-5
    Xuu: -110.0e-5
    Xuuu: -215.0e-5
    Xvv: -899.0e-5
    Xrr: 18.0e-5
    Xdd: -95.0e-5
    Xudd: -190.0e-5
    Xrv: 798.0e-5
    Xvd: 93.0e-5
    Xuvd: 93.0e-5
    Yvdot: -748.0e-5
    Yrdot: -9.354e-5
    Yv: -1160.0e-5
    Yr: -499.0e-5
    Yvvv: -8078.0e-5
    Yvvr: 15356.0e-5
    Yvu: -1160.0e-5
    Yru: -499.0e-5
    Yd: 278.0e-5
    Yddd: -90.0e-5
    Yud: 556.0e-5
    Yuud: 278.0e-5
    Yvdd: -4.0e-5
    Yvvd: 1190.0e-5
    Y0: -4.0e-5
    Y0u: -8.0e-5
    Y0uu: -4.0e-5
    Nvdot: 4.646e-5
    Nrdot: -43.8e-5
    Nv: -264.0e-5
    Nr: -166.0e-5
    Nvvv: 1636.0e-5
    Nvvr: -5483.0e-5
    Nvu: -264.0e-5
    Nru: -166.0e-5
    Nd: -139.0e-5
    Nddd: 45.0e-5
    Nud: -278.0e-5
    Nuud: -139.0e-5
    Nvdd: 13.0e-5
    Nvvd: -489.0e-5
    N0: 3.0e-5
    N0u: 6.0e-5
    N0uu: 3.0e-5
