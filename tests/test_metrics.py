"""Metrics on synthetic tracks with known answers (no ship, no engine)."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from shipsim.metrics import crossing_time, fit_circle, turning_metrics
from shipsim.trajectory import Trajectory


def circle_track(R=500.0, U=6.0, psi0_deg=37.0, x0=1234.0, y0=-987.0, side=1, t_app=30.0, dt=1.7, turns=2.2):
    """Straight approach for t_app, then a circle of radius R at speed U (midship track; v = 0).

    Sampled every dt (deliberately not a divisor of the crossing times).
    """
    r = side * U / R
    t_turn = turns * 2 * math.pi / abs(r)
    t = np.arange(0.0, t_app + t_turn, dt)
    t = np.concatenate([t[t < t_app], [t_app], t[t > t_app]])
    psi0 = math.radians(psi0_deg)
    tau = np.clip(t - t_app, 0, None)
    psi = psi0 + r * tau
    # position: straight until t_app, then an arc of the circle
    xa = x0 + U * np.minimum(t, t_app) * math.cos(psi0)
    ya = y0 + U * np.minimum(t, t_app) * math.sin(psi0)
    x = xa + (np.sin(psi) - math.sin(psi0)) / r * U
    y = ya - (np.cos(psi) - math.cos(psi0)) / r * U
    rr = np.where(t >= t_app, r, 0.0)
    z = np.zeros_like(t)
    k_order = int(np.nonzero(t == t_app)[0][0])
    delta = np.where(t >= t_app, side * math.radians(35), 0.0)
    return Trajectory(t=t, x=x, y=y, psi=psi, u=np.full_like(t, U), v=z, r=rr, delta=delta, delta_cmd=delta), k_order


@pytest.mark.parametrize("side", [1, -1])
def test_circle_figures(side):
    R, U = 500.0, 6.0
    traj, k = circle_track(R=R, U=U, side=side)
    m = turning_metrics(traj, k, L=100.0, U0=U)
    assert m.side == ("starboard" if side > 0 else "port")
    assert m.advance_m == pytest.approx(R, rel=1e-6)
    assert m.transfer_m == pytest.approx(R, rel=1e-6)
    assert m.tactical_diameter_m == pytest.approx(2 * R, rel=1e-6)
    assert m.max_advance_m == pytest.approx(R, rel=1e-7)  # interpolated between samples
    assert m.max_transfer_m == pytest.approx(2 * R, rel=1e-7)
    assert m.time_to_90_s == pytest.approx(math.pi / 2 * R / U, rel=1e-9)
    assert m.time_to_180_s == pytest.approx(math.pi * R / U, rel=1e-9)
    assert m.time_to_360_s == pytest.approx(2 * math.pi * R / U, rel=1e-9)
    assert m.steady_turning_diameter_m == pytest.approx(2 * R, rel=1e-9)
    assert m.steady_diameter_from_rate_m == pytest.approx(2 * R, rel=1e-12)
    assert m.steady_speed_ratio == pytest.approx(1.0)
    assert m.advance_m / 100.0 == m.to_dict()["advance_L"]


def test_invariant_to_translation_and_rotation():
    a, ka = circle_track(psi0_deg=0.0, x0=0.0, y0=0.0)
    b, kb = circle_track(psi0_deg=-123.0, x0=5e4, y0=-3e4)
    ma, mb = turning_metrics(a, ka, 100.0, 6.0), turning_metrics(b, kb, 100.0, 6.0)
    for key in ("advance_m", "transfer_m", "tactical_diameter_m", "steady_turning_diameter_m", "time_to_180_s"):
        assert getattr(ma, key) == pytest.approx(getattr(mb, key), rel=1e-9, abs=1e-9)


def test_spiral_track_against_quadrature():
    """A track whose heading grows as ψ = a t² (a clothoid-like spiral): the 90° and 180° positions come from
    scipy quad of the exact velocity, the crossing times from √(ψ/a). Sampled coarsely (dt = 0.9 s)."""
    a, U, psi0 = 2e-4, 5.0, math.radians(20.0)
    dt = 0.9
    t = np.arange(0.0, 300.0, dt)
    psi = psi0 + a * t * t
    x = np.array([quad(lambda s: U * math.cos(psi0 + a * s * s), 0, ti, epsabs=1e-12)[0] for ti in t]) + 100.0
    y = np.array([quad(lambda s: U * math.sin(psi0 + a * s * s), 0, ti, epsabs=1e-12)[0] for ti in t]) - 50.0
    traj = Trajectory(t=t, x=x, y=y, psi=psi, u=np.full_like(t, U), v=np.zeros_like(t), r=2 * a * t,
                      delta=np.full_like(t, 0.1), delta_cmd=np.full_like(t, 0.1))
    m = turning_metrics(traj, 0, L=50.0, U0=U)
    t90, t180 = math.sqrt((math.pi / 2) / a), math.sqrt(math.pi / a)
    assert m.time_to_90_s == pytest.approx(t90, rel=1e-6)
    assert m.time_to_180_s == pytest.approx(t180, rel=1e-6)

    def pos(T):
        X = quad(lambda s: U * math.cos(psi0 + a * s * s), 0, T, epsabs=1e-12)[0]
        Y = quad(lambda s: U * math.sin(psi0 + a * s * s), 0, T, epsabs=1e-12)[0]
        c, s_ = math.cos(psi0), math.sin(psi0)
        return X * c + Y * s_, -X * s_ + Y * c

    adv, tr = pos(t90)
    _, td = pos(t180)
    assert m.advance_m == pytest.approx(adv, rel=1e-6)
    assert m.transfer_m == pytest.approx(tr, rel=1e-6)
    assert m.tactical_diameter_m == pytest.approx(td, rel=1e-6)
    # yaw rate grows all the time: never steady, and the figures say so instead of inventing a diameter
    assert math.isnan(m.steady_turning_diameter_m)
    assert any("not steady" in n or "too short" in n for n in m.notes)


def test_crossing_between_samples():
    t = np.array([0.0, 1.0, 2.0])
    y = t ** 3 / 3  # y' = t²
    tc, k = crossing_time(t, y, t * t, 1.0)  # exact crossing at 3^(1/3)
    assert k == 1 and tc == pytest.approx(3 ** (1 / 3), rel=1e-12)
    assert math.isnan(crossing_time(t, y, t * t, 10.0)[0])


def test_not_reached_is_reported():
    traj, k = circle_track(turns=0.4)
    m = turning_metrics(traj, k, 100.0, 6.0)
    assert math.isnan(m.tactical_diameter_m) and not math.isnan(m.advance_m)
    assert any("180" in n for n in m.notes)


def test_fit_circle():
    th = np.linspace(0, 5, 50)
    xc, yc, R = fit_circle(3 + 7 * np.cos(th), -2 + 7 * np.sin(th))
    assert (xc, yc, R) == pytest.approx((3, -2, 7))
