"""Independent reference for the Mariner: the equations of shared/data/mariner.md written out term by term
(scalar Python, no shipsim import), integrated with scipy's DOP853 at rtol 1e-10, with the figures found by
solve_ivp events. Used to check the engine, the conventions and the metrics at once.

Source: Chislett & Strøm-Tejsen (1965), Hy-5, as specified in the data sheet (absorbed factorials, SNAME
prime-I basis, rigid-body terms inside the coefficients, positive δ to port, actuator δ̇ = δc − δ clipped to
±5 °/s, |δc| ≤ 40°).
"""
import math

from scipy.integrate import solve_ivp

L, U0, RHO = 160.93, 7.7175, 1025.0
m, Iz, xG = 798e-5, 39.2e-5, -0.023
E = 1e-5
Xudot, Xu, Xuu, Xuuu, Xvv, Xrr, Xdd, Xudd, Xrv, Xvd, Xuvd = (
    -42 * E, -184 * E, -110 * E, -215 * E, -899 * E, 18 * E, -95 * E, -190 * E, 798 * E, 93 * E, 93 * E)
Yvdot, Yrdot, Yv, Yr, Yvvv, Yvvr, Yvu, Yru, Yd, Yddd, Yud, Yuud, Yvdd, Yvvd, Y0, Y0u, Y0uu = (
    -748 * E, -9.354 * E, -1160 * E, -499 * E, -8078 * E, 15356 * E, -1160 * E, -499 * E, 278 * E, -90 * E,
    556 * E, 278 * E, -4 * E, 1190 * E, -4 * E, -8 * E, -4 * E)
Nvdot, Nrdot, Nv, Nr, Nvvv, Nvvr, Nvu, Nru, Nd, Nddd, Nud, Nuud, Nvdd, Nvvd, N0, N0u, N0uu = (
    4.646 * E, -43.8 * E, -264 * E, -166 * E, 1636 * E, -5483 * E, -264 * E, -166 * E, -139 * E, 45 * E,
    -278 * E, -139 * E, 13 * E, -489 * E, 3 * E, 6 * E, 3 * E)
m11 = m - Xudot
m22, m23 = m - Yvdot, m * xG - Yrdot
m32, m33 = m * xG - Nvdot, Iz - Nrdot
DMAX, RATE = math.radians(40), math.radians(5)


def rhs(t, s, delta_c_set):
    """s = [du, v, r, x, y, psi, delta_set]; delta_c_set is the command in the set's sign [rad]."""
    du, vd, rd, x, y, psi, d = s
    U = math.sqrt((U0 + du) ** 2 + vd ** 2)
    u, v, r = du / U, vd / U, rd * L / U
    dc = max(-DMAX, min(DMAX, delta_c_set))
    ddot = max(-RATE, min(RATE, dc - d))
    X = (Xu * u + Xuu * u ** 2 + Xuuu * u ** 3 + Xvv * v ** 2 + Xrr * r ** 2 + Xrv * r * v + Xdd * d ** 2
         + Xudd * u * d ** 2 + Xvd * v * d + Xuvd * u * v * d)
    Y = (Yv * v + Yr * r + Yvvv * v ** 3 + Yvvr * v ** 2 * r + Yvu * v * u + Yru * r * u + Yd * d
         + Yddd * d ** 3 + Yud * u * d + Yuud * u ** 2 * d + Yvdd * v * d ** 2 + Yvvd * v ** 2 * d
         + Y0 + Y0u * u + Y0uu * u ** 2)
    N = (Nv * v + Nr * r + Nvvv * v ** 3 + Nvvr * v ** 2 * r + Nvu * v * u + Nru * r * u + Nd * d
         + Nddd * d ** 3 + Nud * u * d + Nuud * u ** 2 * d + Nvdd * v * d ** 2 + Nvvd * v ** 2 * d
         + N0 + N0u * u + N0uu * u ** 2)
    det = m22 * m33 - m23 * m32
    return [X * U ** 2 / L / m11,
            (m33 * Y - m23 * N) / det * U ** 2 / L,
            (-m32 * Y + m22 * N) / det * U ** 2 / L ** 2,
            (U0 + du) * math.cos(psi) - vd * math.sin(psi),
            (U0 + du) * math.sin(psi) + vd * math.cos(psi),
            rd, ddot]


def turning_circle(rudder_user_deg: float, approach_s: float = 100.0, rtol: float = 1e-10):
    """Advance, transfer, tactical diameter [m] and times to 90°/180° [s] from the order, by DOP853."""
    s0 = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    a = solve_ivp(rhs, (0, approach_s), s0, method="DOP853", rtol=rtol, atol=1e-12, args=(0.0,))
    so = a.y[:, -1]
    side = 1 if rudder_user_deg > 0 else -1
    cmd = -math.radians(rudder_user_deg)  # user positive = starboard; the set's positive δ = port

    def ev(level):
        f = lambda t, s, c: side * (s[5] - so[5]) - math.radians(level)
        f.terminal = level == 180
        f.direction = 1
        return f

    b = solve_ivp(rhs, (approach_s, approach_s + 2000), so, method="DOP853", rtol=rtol, atol=1e-12,
                  args=(cmd,), events=[ev(90), ev(180)])
    c, s = math.cos(so[5]), math.sin(so[5])

    def frame(p):
        dx, dy = p[3] - so[3], p[4] - so[4]
        return dx * c + dy * s, side * (-dx * s + dy * c)

    p90, p180 = b.y_events[0][0], b.y_events[1][0]
    adv, tr = frame(p90)
    _, td = frame(p180)
    return {"advance_m": adv, "transfer_m": tr, "tactical_diameter_m": td,
            "time_to_90_s": b.t_events[0][0] - approach_s, "time_to_180_s": b.t_events[1][0] - approach_s,
            "psi_order_deg": math.degrees(so[5])}
