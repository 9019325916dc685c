"""Cross-flow drag (seed 004 strip integral): exact integration against a fine numerical integral."""
import numpy as np
import pytest

from shipsim.model.base import Kinematics
from shipsim.model.crossflow import CrossFlowDrag

L = 3.0


def _fine(v, r, xs, T, C):
    x = np.linspace(xs[0], xs[-1], 400001)
    g = np.interp(x, xs, T) * np.interp(x, xs, C)
    w = v[:, None] + x * r[:, None]
    f = g * np.abs(w) * w
    return np.trapezoid(f, x, axis=1), np.trapezoid(f * x, x, axis=1)


@pytest.mark.parametrize("table", [False, True])
def test_against_fine_integral(table):
    rng = np.random.default_rng(3)
    v, r = rng.normal(0, 0.5, 40), rng.normal(0, 0.5, 40)
    v[0], r[1] = 0.0, 0.0  # pure yaw, pure sway
    if table:
        xs, T, C = (-1.5, -0.7, 0.4, 1.5), (0.10, 0.13, 0.13, 0.08), (0.9, 0.6, 0.55, 0.8)
    else:
        xs, T, C = (-1.5, 1.5), (0.13, 0.13), (0.6, 0.6)
    cf = CrossFlowDrag(xs, T, C, "full", 1000.0)
    IY, IN = cf._uniform_integrals(v, r) if cf._g_uniform is not None else cf.integrals(v, r)
    FY, FN = _fine(v, r, np.array(xs), np.array(T), np.array(C))
    assert np.allclose(IY, FY, rtol=1e-7, atol=1e-10) and np.allclose(IN, FN, rtol=1e-7, atol=1e-10)


def test_uniform_closed_form_equals_quadrature_path():
    rng = np.random.default_rng(4)
    v, r = rng.normal(0, 0.5, 40), rng.normal(0, 0.5, 40)
    a = CrossFlowDrag((-1.5, 1.5), (0.13, 0.13), (0.6, 0.6), "full", 1000.0)
    b = CrossFlowDrag((-1.5, 1.5), (0.13, 0.13), (0.6, 0.6 * (1 + 1e-15)), "full", 1000.0)  # forces Gauss path
    assert b._g_uniform is None and a._g_uniform is not None
    assert np.allclose(a._uniform_integrals(v, r), b.integrals(v, r), rtol=1e-12, atol=1e-15)
    for mode in ("full", "yaw_only"):
        fa = CrossFlowDrag((-1.5, 1.5), (0.13, 0.13), (0.6, 0.6), mode, 1000.0).forces(_kin(v, r))
        fb = CrossFlowDrag((-1.5, 1.5), (0.13, 0.13), (0.6, 0.6 * (1 + 1e-15)), mode, 1000.0).forces(_kin(v, r))
        assert np.allclose(fa, fb, rtol=1e-12, atol=1e-12)


def _kin(v, r):
    v, r = np.atleast_1d(np.asarray(v, float)), np.atleast_1d(np.asarray(r, float))
    return Kinematics(u=np.full_like(v, 1.5), v=v, r=r, delta=0 * v, U=np.hypot(1.5, v))


def test_pure_yaw_no_sway_force_for_symmetric_draft():
    cf = CrossFlowDrag((-1.5, 0.0, 1.5), (0.1, 0.14, 0.1), (0.6, 0.6, 0.6), "full", 1000.0)
    X, Y, N = cf.forces(_kin([0.0, 0.0], [0.3, -0.2]))
    assert np.allclose(Y, 0.0, atol=1e-14) and np.all(N[0] < 0) and np.all(N[1] > 0)  # yaw damping


def test_yaw_only_mode_zero_at_zero_yaw_rate():
    cf = CrossFlowDrag((-1.5, 1.5), (0.13, 0.13), (0.6, 0.6), "yaw_only", 1000.0)
    X, Y, N = cf.forces(_kin([0.3, -0.2, 0.0], [0.0, 0.0, 0.0]))
    assert np.all(Y == 0.0) and np.all(N == 0.0)
    full = CrossFlowDrag((-1.5, 1.5), (0.13, 0.13), (0.6, 0.6), "full", 1000.0)
    _, Yf, _ = full.forces(_kin([0.3], [0.0]))
    assert Yf[0] == pytest.approx(-0.5 * 1000 * 0.13 * 0.6 * 3.0 * 0.09)  # ½ρ T C_d L v|v|, sign opposing v
