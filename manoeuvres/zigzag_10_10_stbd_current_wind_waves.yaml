# 10/10 zig-zag first to starboard in a real environment (model scale, for DTMB 5512): a 0.1 m/s current towards
# east, a 3 m/s wind from north-west and an irregular JONSWAP sea from the north.
# The seed's first-order wave model takes the wave slope as uniform over the hull, so it holds for waves long
# compared with the ship: here a swell of
# 25 m wavelength (8 L) at model scale.
type: zigzag
title: Zig-zag 10/10 first to starboard, in current, wind and waves
rudder_deg: 10
heading_deg: 10
approach:
  distance_L: 5
stop:
  executes: 5
  max_duration:
    distance_L: 150
environment:
  current:
    speed_m_s: 0.10
    towards_deg: 90          # the direction the current flows towards
  wind:
    speed_m_s: 3.0
    from_deg: 315            # the direction the wind comes from
    rho_air_kg_m3: 1.225
  waves:
    spectrum: jonswap        # regular | pierson_moskowitz | jonswap
    height_m: 0.03           # significant height (model scale)
    period_s: 4.0            # peak period: 25 m wavelength
    components: 40
    seed: 1
    from_deg: 0
    rho_kg_m3: 997.561
    mean_drift: {CX: -0.05, CY: 0.10, CN: 0.0}
