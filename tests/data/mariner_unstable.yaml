# FIXTURE, not a ship. The Mariner coefficients with Yr, Nr, Yru, Nru read as hydrodynamic values (rigid-body terms added by the engine; Xrv = m' removed because the engine adds m v r) and without the propeller-asymmetry terms. Under this reading C = Yv'(Nr' - m'x_G') - Nv'(Yr' - m') = -1.7e-5 (the figure the data sheet quotes): a symmetric, course-unstable ship for the spiral and pull-out tests.
title: Mariner hull read as the data sheet's stability figure reads it (course-unstable test fixture)
sources:
- shared/data/mariner.md coefficients; this reading is NOT the published model
notes: 'FIXTURE, not a ship. The Mariner coefficients with Yr, Nr, Yru, Nru read as hydrodynamic values (rigid-body
  terms added by the engine; Xrv = m'' removed because the engine adds m v r) and without the propeller-asymmetry
  terms. Under this reading C = Yv''(Nr'' - m''x_G'') - Nv''(Yr'' - m'') = -1.7e-5 (the figure the data sheet quotes):
  a symmetric, course-unstable ship for the spiral and pull-out tests.'
particulars:
  L_pp_m: 160.93
  rho_kg_m3: 1025.0
  U0_m_s: 7.7175
  ship_type: general
mass:
  basis: L2
  m_nd: 0.00798
  x_G_nd: -0.023
  I_z_nd: 0.000392
  inertia_about: midship
steering_gear:
  max_angle_deg: 40.0
  max_rate_deg_s: 5.0
  time_constant_s: 1.0
hull:
  basis: L2
  factorials: absorbed
  rigid_body: added_by_engine
  rudder_sign: positive_to_port
  asymmetric_terms: []
  derivatives:
    Xudot: -0.00042
    Xu: -0.00184
    Xuu: -0.0011
    Xuuu: -0.00215
    Xvv: -0.00899
    Xrr: 0.00018
    Xdd: -0.00095
    Xudd: -0.0019
    Xvd: 0.00093
    Xuvd: 0.00093
    Yvdot: -0.00748
    Yrdot: -9.354e-05
    Yv: -0.0116
    Yr: -0.00499
    Yvvv: -0.08078
    Yvvr: 0.15356
    Yvu: -0.0116
    Yru: -0.00499
    Yd: 0.00278
    Yddd: -0.0009
    Yud: 0.00556
    Yuud: 0.00278
    Yvdd: -4.0e-05
    Yvvd: 0.0119
    Nvdot: 4.646e-05
    Nrdot: -0.000438
    Nv: -0.00264
    Nr: -0.00166
    Nvvv: 0.01636
    Nvvr: -0.05483
    Nvu: -0.00264
    Nru: -0.00166
    Nd: -0.00139
    Nddd: 0.00045
    Nud: -0.00278
    Nuud: -0.00139
    Nvdd: 0.00013
    Nvvd: -0.00489
