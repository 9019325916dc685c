"""Manoeuvring figures as pure functions of trajectories (no ship, no engine).

Everything is measured at the midship point, from the rudder-order position, in the frame of the heading at
the order (see ``../shared/data/imo.md`` and docs/conventions.md). Crossing times and positions are found
by cubic Hermite interpolation between samples, using the rates (ψ̇ = r, ẋ, ẏ) the trajectory carries,
so the error is of fourth order in the step, like the integrator's — not the nearest sample.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from shipsim.trajectory import Trajectory

STEADY_WINDOW_DEG = 360.0
STEADY_TOLERANCE = 0.01


def hermite(t0, t1, y0, y1, d0, d1, tq):
    """Cubic Hermite interpolant through (t0, y0, y0') and (t1, y1, y1') evaluated at tq."""
    h = t1 - t0
    s = (tq - t0) / h
    h00 = (1 + 2 * s) * (1 - s) ** 2
    h10 = s * (1 - s) ** 2
    h01 = s * s * (3 - 2 * s)
    h11 = s * s * (s - 1)
    return h00 * y0 + h10 * h * d0 + h01 * y1 + h11 * h * d1


def crossing_time(t, y, ydot, level, start: int = 0):
    """First time ≥ t[start] at which y(t) rises through ``level``, Hermite-interpolated.

    Parameters
    ----------
    t, y, ydot : ndarray
        Samples of a function and its derivative.
    level : float
        Level to cross (in y's units).
    start : int
        Index to search from.

    Returns
    -------
    (time, k) : (float, int)
        Crossing time and the index k with t[k] ≤ time ≤ t[k+1]; (nan, -1) when never reached.
    """
    above = np.nonzero(y[start:] >= level)[0]
    if above.size == 0:
        return float("nan"), -1
    k1 = start + int(above[0])
    if k1 == start:
        return float(t[k1]), k1
    k = k1 - 1
    a, b = float(t[k]), float(t[k + 1])
    fa = float(y[k]) - level
    lo, hi = a, b
    # bisection on the cubic: robust, and 60 halvings reach round-off
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        fm = hermite(a, b, y[k], y[k + 1], ydot[k], ydot[k + 1], mid) - level
        if (fm >= 0) == (fa >= 0):
            lo, fa = mid, fm
        else:
            hi = mid
    return 0.5 * (lo + hi), k


def interpolate_at(traj: Trajectory, tq: float, k: int) -> dict:
    """Midship position, heading and speed at time tq within the step [t[k], t[k+1]] (Hermite)."""
    t = traj.t
    a, b = t[k], t[k + 1]
    xd, yd = traj.xdot, traj.ydot
    return {
        "x": float(hermite(a, b, traj.x[k], traj.x[k + 1], xd[k], xd[k + 1], tq)),
        "y": float(hermite(a, b, traj.y[k], traj.y[k + 1], yd[k], yd[k + 1], tq)),
        "psi": float(hermite(a, b, traj.psi[k], traj.psi[k + 1], traj.r[k], traj.r[k + 1], tq)),
        "U": float(np.interp(tq, [a, b], [traj.U[k], traj.U[k + 1]])),
    }


def refined_max(t, y, ydot, k: int):
    """Maximum of the Hermite interpolant near sample k, the largest sample of y: (value, time).

    Searches the two steps on either side of k by golden-section on the cubic (exact to the interpolant,
    so the error is of fourth order in the step, not the second order of the largest sample).
    """
    best, best_t = float(y[k]), float(t[k])
    g = (math.sqrt(5) - 1) / 2
    for j in (k - 1, k):
        if j < 0 or j + 1 >= len(t):
            continue
        a, b = float(t[j]), float(t[j + 1])
        f = lambda tq: hermite(a, b, y[j], y[j + 1], ydot[j], ydot[j + 1], tq)
        lo, hi = a, b
        for _ in range(80):
            c, d = hi - g * (hi - lo), lo + g * (hi - lo)
            if f(c) > f(d):
                hi = d
            else:
                lo = c
        tm = 0.5 * (lo + hi)
        if float(f(tm)) > best:
            best, best_t = float(f(tm)), tm
    return best, best_t


def fit_circle(x, y):
    """Least-squares circle through points (Kåsa fit): returns (xc, yc, R) [m]."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    xm, ym = x.mean(), y.mean()
    xs, ys = x - xm, y - ym
    A = np.column_stack([xs, ys, np.ones_like(xs)])
    rhs = xs * xs + ys * ys
    sol, *_ = np.linalg.lstsq(A, rhs, rcond=None)
    xc, yc = sol[0] / 2, sol[1] / 2
    R = math.sqrt(sol[2] + xc * xc + yc * yc)
    return xc + xm, yc + ym, R


def order_frame(traj: Trajectory, k_order: int):
    """Along-course and starboard-lateral coordinates of midship relative to the order position [m]."""
    x0, y0, psi0 = traj.x[k_order], traj.y[k_order], traj.psi[k_order]
    dx, dy = traj.x - x0, traj.y - y0
    c, s = math.cos(psi0), math.sin(psi0)
    return dx * c + dy * s, -dx * s + dy * c


@dataclass(frozen=True)
class TurningMetrics:
    """Turning-circle figures of one run (lengths in metres and in ship lengths; NaN = not reached).

    ``transfer_m`` and ``tactical_diameter_m`` are distances (positive whichever the side); ``side`` says
    which way the ship turned. ``notes`` lists what was not reached or not steady, and why.
    """

    side: str
    rudder_deg: float
    L_m: float
    t_order_s: float
    advance_m: float
    transfer_m: float
    tactical_diameter_m: float
    max_advance_m: float
    max_transfer_m: float
    time_to_90_s: float
    time_to_180_s: float
    time_to_360_s: float
    speed_at_90_m_s: float
    speed_at_180_m_s: float
    speed_at_270_m_s: float
    speed_at_360_m_s: float
    steady_turning_diameter_m: float
    steady_diameter_from_rate_m: float
    steady_speed_ratio: float
    steady_drift_deg: float
    steady_yaw_rate_deg_s: float
    steady_yaw_rate_nd: float
    steady_rule: str
    notes: tuple = field(default_factory=tuple)
    steady_heel_deg: float = float("nan")  # tan θ = V²BG/(gR·GM), when the ship file gives GM and BG

    def to_dict(self) -> dict:
        """Flat dict; lengths also in ship lengths (keys ending in ``_L``)."""
        d = asdict(self)
        d["notes"] = list(self.notes)
        for key in ("advance", "transfer", "tactical_diameter", "max_advance", "max_transfer",
                    "steady_turning_diameter", "steady_diameter_from_rate"):
            d[f"{key}_L"] = d[f"{key}_m"] / self.L_m
        return d

    def to_pandas(self):
        """One-row DataFrame of :meth:`to_dict`."""
        import pandas as pd

        d = self.to_dict()
        d["notes"] = "; ".join(d["notes"])
        return pd.DataFrame([d])


def turning_metrics(traj: Trajectory, k_order: int, L: float, U0: float, side: int | None = None,
                    steady_window_deg: float = STEADY_WINDOW_DEG,
                    steady_tolerance: float = STEADY_TOLERANCE) -> TurningMetrics:
    """Turning-circle figures of a trajectory.

    Parameters
    ----------
    traj : Trajectory
        The run, sampled at least through the turn.
    k_order : int
        Sample index of the rudder order (the position and heading the figures are measured from).
    L : float
        Ship length [m].
    U0 : float
        Approach speed for the speed ratio [m/s].
    side : int, optional
        +1 starboard turn, −1 port; by default the sign of the rudder command after the order.
    steady_window_deg : float
        Heading change over which steadiness is judged: the last window of the run [deg].
    steady_tolerance : float
        Steady when (max − min)/|mean| of r and of U over that window are both below this [-].
    """
    if side is None:
        cmd = traj.delta_cmd[k_order:]
        side = int(np.sign(cmd[np.nonzero(cmd)[0][0]])) if np.any(cmd != 0) else 1
    sname = "starboard" if side > 0 else "port"
    t_order = float(traj.t[k_order])
    dpsi = side * (traj.psi - traj.psi[k_order])
    ddpsi = side * traj.r
    along, lat = order_frame(traj, k_order)
    notes = []

    def at(level_deg):
        tc, k = crossing_time(traj.t, dpsi, ddpsi, math.radians(level_deg), start=k_order)
        if k < 0:
            notes.append(f"heading change {level_deg:g} deg not reached")
            return float("nan"), None
        return tc, interpolate_at(traj, tc, k) if k + 1 < len(traj.t) else None

    def frame(p):
        if p is None:
            return float("nan"), float("nan")
        x0, y0, psi0 = traj.x[k_order], traj.y[k_order], traj.psi[k_order]
        dx, dy = p["x"] - x0, p["y"] - y0
        c, s = math.cos(psi0), math.sin(psi0)
        return dx * c + dy * s, side * (-dx * s + dy * c)

    t90, p90 = at(90.0)
    t180, p180 = at(180.0)
    t270, p270 = at(270.0)
    t360, p360 = at(360.0)
    adv, tr = frame(p90)
    _, td = frame(p180)
    k_end = len(traj.t) if math.isnan(t360) else int(np.searchsorted(traj.t, t360)) + 1
    c0, s0 = math.cos(traj.psi[k_order]), math.sin(traj.psi[k_order])
    xd, yd = traj.xdot, traj.ydot
    along_dot = xd * c0 + yd * s0
    lat_dot = side * (-xd * s0 + yd * c0)
    if k_end > k_order + 1:
        ka = k_order + int(np.argmax(along[k_order:k_end]))
        kt = k_order + int(np.argmax(side * lat[k_order:k_end]))
        max_adv = refined_max(traj.t, along, along_dot, ka)[0]
        max_tr = refined_max(traj.t, side * lat, lat_dot, kt)[0]
    else:
        max_adv = max_tr = float("nan")

    # steady phase: the last `steady_window_deg` of heading change in the run
    total = dpsi[-1]
    steady = dict(D=float("nan"), Dr=float("nan"), ratio=float("nan"), drift=float("nan"), r=float("nan"),
                  rnd=float("nan"))
    rule = (f"last {steady_window_deg:g} deg of heading change; steady when r and U vary < "
            f"{100 * steady_tolerance:g} % over it")
    if total >= steady_window_deg * math.pi / 180 + math.pi / 2:
        ks = int(np.nonzero(dpsi >= total - math.radians(steady_window_deg))[0][0])
        ks = max(ks, k_order)
        r_w, U_w = np.abs(traj.r[ks:]), traj.U[ks:]
        var_r = (r_w.max() - r_w.min()) / abs(r_w.mean())
        var_U = (U_w.max() - U_w.min()) / abs(U_w.mean())
        if var_r < steady_tolerance and var_U < steady_tolerance:
            _, _, R = fit_circle(traj.x[ks:], traj.y[ks:])
            Uf, rf = float(traj.U[-1]), float(abs(traj.r[-1]))
            steady = dict(D=2 * R, Dr=2 * Uf / rf, ratio=Uf / U0,
                          drift=math.degrees(float(traj.drift[-1])) * side,
                          r=math.degrees(rf), rnd=rf * L / Uf)
        else:
            notes.append(f"not steady: over the last {steady_window_deg:g} deg r varied "
                         f"{100 * var_r:.2g} % and U {100 * var_U:.2g} %")
    else:
        notes.append(f"run too short to judge a steady turn (needs {steady_window_deg + 90:g} deg of "
                     f"heading change, had {math.degrees(total):.0f})")

    return TurningMetrics(
        side=sname, rudder_deg=math.degrees(float(traj.delta_cmd[min(k_order, len(traj.t) - 1)])),
        L_m=L, t_order_s=t_order, advance_m=adv, transfer_m=tr, tactical_diameter_m=td,
        max_advance_m=max_adv, max_transfer_m=max_tr,
        time_to_90_s=t90 - t_order, time_to_180_s=t180 - t_order, time_to_360_s=t360 - t_order,
        speed_at_90_m_s=p90["U"] if p90 else float("nan"), speed_at_180_m_s=p180["U"] if p180 else float("nan"),
        speed_at_270_m_s=p270["U"] if p270 else float("nan"),
        speed_at_360_m_s=p360["U"] if p360 else float("nan"),
        steady_turning_diameter_m=steady["D"], steady_diameter_from_rate_m=steady["Dr"],
        steady_speed_ratio=steady["ratio"], steady_drift_deg=steady["drift"], steady_yaw_rate_deg_s=steady["r"],
        steady_yaw_rate_nd=steady["rnd"], steady_rule=rule, notes=tuple(notes))


# --------------------------------------------------------------------------------------------------------
# Zig-zag
# --------------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class ZigZagMetrics:
    """Zig-zag figures of one run (angles in degrees, times in seconds from the first execute).

    Definitions (shared/data/imo.md): executes when the heading deviation from the original heading (at the
    first execute) reaches ±ψ; overshoot i = the heading's excursion beyond ψ after the (i+1)-th execute;
    initial turning time = time to the second execute; time to check yaw = second execute to the first heading
    peak; overshoot width i = how long the heading stays beyond ψ in overshoot i; period = mean time between
    executes two apart (one full cycle), from the second execute on (the first
    execute is not at a trigger, so its cycle is shorter).
    """

    first_side: str
    rudder_deg: float
    heading_deg: float
    L_m: float
    execute_times_s: tuple
    execute_positions_m: tuple
    overshoots_deg: tuple
    overshoot_times_s: tuple
    overshoot_widths_s: tuple
    initial_turning_time_s: float
    time_to_check_yaw_s: float
    period_s: float
    max_yaw_rate_deg_s: float
    speed_loss: float
    notes: tuple = field(default_factory=tuple)

    def to_dict(self) -> dict:
        d = asdict(self)
        for key in ("execute_times_s", "execute_positions_m", "overshoots_deg", "overshoot_times_s",
                    "overshoot_widths_s", "notes"):
            d[key] = [list(x) if isinstance(x, tuple) else x for x in d[key]]
        for i, name in enumerate(("first", "second", "third")):
            d[f"{name}_overshoot_deg"] = self.overshoots_deg[i] if len(self.overshoots_deg) > i else float("nan")
        return d


def _peak_after(traj, y, ydot, start):
    """Value and time of the first maximum of y after sample ``start`` (y' = ydot), on the Hermite
    interpolant; NaNs when y is still rising at the end of the run."""
    down = np.nonzero(ydot[start + 1:] <= 0)[0]
    if down.size == 0:
        return float("nan"), float("nan")
    k = start + 1 + int(down[0])
    return refined_max(traj.t, y, ydot, k - 1 if y[k - 1] >= y[k] else k)


def zigzag_metrics(traj: Trajectory, k_first: int, heading_deg: float, first_side: int, L: float,
                   U0: float) -> ZigZagMetrics:
    """Zig-zag figures from a trajectory (pure: executes are re-derived from the heading history).

    Parameters
    ----------
    traj : Trajectory
        The run.
    k_first : int
        Sample of the first execute.
    heading_deg : float
        Trigger deviation ψ [deg].
    first_side : int
        +1 first to starboard, −1 first to port.
    L, U0 : float
        Ship length [m] and approach speed [m/s].
    """
    trig = math.radians(heading_deg)
    e = traj.psi - traj.psi[k_first]
    r = traj.r
    t0 = float(traj.t[k_first])
    times, ks = [t0], [k_first]
    side = first_side
    notes = []
    # executes: alternate crossings of ±ψ
    while True:
        tc, k = crossing_time(traj.t, side * e, side * r, trig, start=ks[-1] + (1 if len(ks) > 1 else 0))
        if k < 0:
            break
        times.append(tc)
        ks.append(k)
        side = -side
    positions = []
    for tc, k in zip(times, ks):
        if k + 1 < len(traj.t):
            p = interpolate_at(traj, tc, k)
            positions.append((p["x"], p["y"]))
    overs, over_t, widths = [], [], []
    side = first_side
    for j in range(1, len(ks)):
        # after execute j (counter-rudder), the heading keeps swinging toward `side` and peaks
        y = side * e
        val, tpk = _peak_after(traj, y, side * r, ks[j])
        if math.isnan(val):
            notes.append(f"overshoot after execute {j + 1} not completed in the run")
            break
        overs.append(math.degrees(val) - heading_deg)
        over_t.append(tpk - t0)
        back, _ = crossing_time(traj.t, -y, -side * r, -trig, start=ks[j] + 1)
        widths.append(back - times[j] if not math.isnan(back) else float("nan"))
        side = -side
    half = [times[j + 2] - times[j] for j in range(1, len(times) - 2)]  # cycles between trigger executes
    after = slice(k_first, len(traj.t))
    U = traj.U[after]
    return ZigZagMetrics(
        first_side="starboard" if first_side > 0 else "port",
        rudder_deg=math.degrees(float(abs(traj.delta_cmd[k_first]))), heading_deg=heading_deg, L_m=L,
        execute_times_s=tuple(t - t0 for t in times), execute_positions_m=tuple(positions),
        overshoots_deg=tuple(overs), overshoot_times_s=tuple(over_t), overshoot_widths_s=tuple(widths),
        initial_turning_time_s=(times[1] - t0) if len(times) > 1 else float("nan"),
        time_to_check_yaw_s=(over_t[0] - (times[1] - t0)) if over_t else float("nan"),
        period_s=float(np.mean(half)) if half else float("nan"),
        max_yaw_rate_deg_s=math.degrees(float(np.max(np.abs(r[after])))),
        speed_loss=1.0 - float(np.min(U)) / U0, notes=tuple(notes))


# --------------------------------------------------------------------------------------------------------
# Initial turning
# --------------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class InitialTurningMetrics:
    """Initial turning: when the heading has changed ``heading_change_deg`` from the heading at the order,
    the track length travelled (what MSC.137(76) 5.3.2 judges: 'distance travelled'), the advance, and the
    time. Lengths in metres and ship lengths."""

    side: str
    rudder_deg: float
    L_m: float
    heading_change_deg: float
    time_s: float
    track_length_m: float
    advance_m: float
    notes: tuple = field(default_factory=tuple)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["notes"] = list(self.notes)
        d["track_length_L"] = self.track_length_m / self.L_m
        d["advance_L"] = self.advance_m / self.L_m
        return d


def initial_turning_metrics(traj: Trajectory, k_order: int, L: float, side: int,
                            heading_change_deg: float = 10.0) -> InitialTurningMetrics:
    """Initial-turning figures. The track length is the trapezoidal integral of the speed over the samples
    plus the interpolated part of the last step (second order in the step)."""
    dpsi = side * (traj.psi - traj.psi[k_order])
    tc, k = crossing_time(traj.t, dpsi, side * traj.r, math.radians(heading_change_deg), start=k_order)
    notes = []
    if k < 0 or k + 1 >= len(traj.t):
        notes.append(f"heading change {heading_change_deg:g} deg not reached")
        nan = float("nan")
        return InitialTurningMetrics("starboard" if side > 0 else "port",
                                     math.degrees(float(traj.delta_cmd[k_order])), L, heading_change_deg,
                                     nan, nan, nan, tuple(notes))
    U = traj.U
    t = traj.t
    s = float(np.sum(0.5 * (U[k_order + 1:k + 1] + U[k_order:k]) * np.diff(t[k_order:k + 1])))
    Uc = np.interp(tc, [t[k], t[k + 1]], [U[k], U[k + 1]])
    s += 0.5 * (U[k] + Uc) * (tc - t[k])
    p = interpolate_at(traj, tc, k)
    c0, s0 = math.cos(traj.psi[k_order]), math.sin(traj.psi[k_order])
    adv = (p["x"] - traj.x[k_order]) * c0 + (p["y"] - traj.y[k_order]) * s0
    return InitialTurningMetrics("starboard" if side > 0 else "port",
                                 math.degrees(float(traj.delta_cmd[k_order])), L, heading_change_deg,
                                 tc - float(t[k_order]), s, adv, tuple(notes))


# --------------------------------------------------------------------------------------------------------
# Spirals and pull-out
# --------------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class SpiralMetrics:
    """r'–δ curve of a spiral and its hysteresis loop (width in rudder angle [deg], height in r' [-]).

    ``points`` are dicts with delta_deg, r_nd, r_deg_s, U_m_s, steady (and the pass for a direct spiral). The
    loop is where the two passes of a direct spiral give yaw rates of opposite sign at the same rudder angle.
    """

    kind: str
    points: tuple
    loop: bool
    loop_width_deg: float
    loop_height_nd: float
    rule: str
    notes: tuple = field(default_factory=tuple)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["points"] = [dict(p) for p in self.points]
        d["notes"] = list(self.notes)
        return d

    def to_pandas(self):
        import pandas as pd

        return pd.DataFrame(list(self.points))


def spiral_turning_point(points) -> int:
    """Index of the point where a direct spiral's rudder sequence turns back (len(points) if it never does)."""
    d = np.array([p["delta_deg"] for p in points])
    step = np.sign(np.diff(d))
    turn = np.nonzero(step[1:] * step[:-1] < 0)[0]
    return int(turn[0]) + 1 if turn.size else len(points)


def spiral_loop(points, tolerance_nd: float) -> tuple:
    """(loop, width [deg], height [r']) from direct-spiral points in the order they were run.

    The sequence is split where it turns back; at each rudder angle present in both passes, the yaw rates of
    the two passes are compared: inside the loop they have opposite signs and differ by more than
    ``tolerance_nd`` (so the residue of an unfinished decay at δ = 0 is not a loop). The width is the span of
    such rudder angles (its resolution is the spacing of the sequence), the height the largest difference.
    """
    d = np.array([p["delta_deg"] for p in points])
    r = np.array([p["r_nd"] for p in points])
    split = spiral_turning_point(points)
    if split >= len(points) - 1:
        return False, 0.0, 0.0
    a = dict(zip(d[:split + 1], r[:split + 1]))
    b = dict(zip(d[split:], r[split:]))
    inside = [(x, abs(a[x] - b[x])) for x in a
              if x in b and a[x] * b[x] < 0 and abs(a[x] - b[x]) > tolerance_nd]
    if not inside:
        return False, 0.0, 0.0
    xs = [x for x, _ in inside]
    return True, float(max(xs) - min(xs)), float(max(h for _, h in inside))


def spiral_metrics(points, kind: str, rule: str, loop_tolerance_nd: float = 0.005) -> SpiralMetrics:
    """Spiral figures from recorded steady points (direct: in the order run; reverse: one per run)."""
    notes = tuple(f"not steady at {p['delta_deg']:g} deg" for p in points if not p.get("steady", True))
    if kind == "direct":
        split = spiral_turning_point(points)
        points = [dict(p, **{"pass": "first" if j <= split else "return"}) for j, p in enumerate(points)]
        loop, w, h = spiral_loop(points, loop_tolerance_nd)
    else:
        loop, w, h = False, float("nan"), float("nan")
    return SpiralMetrics(kind=kind, points=tuple(points), loop=loop, loop_width_deg=w, loop_height_nd=h,
                         rule=rule, notes=notes)


@dataclass(frozen=True)
class PullOutMetrics:
    """Pull-out from a steady turn: yaw rate before, residual after, and the decay time constant."""

    side: str
    rudder_deg: float
    L_m: float
    steady_yaw_rate_deg_s: float
    residual_yaw_rate_deg_s: float
    residual_yaw_rate_nd: float
    time_constant_s: float
    notes: tuple = field(default_factory=tuple)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["notes"] = list(self.notes)
        return d


def pull_out_metrics(traj: Trajectory, k_midship: int, L: float, U0: float, side: int) -> PullOutMetrics:
    """Pull-out figures: residual = mean r over the last 10 % of the run; time constant from a log-linear fit
    of |r − r_res| between 80 % and 20 % of its value at the midship order."""
    r = traj.r
    n = len(r)
    tail = slice(max(k_midship, n - max(3, (n - k_midship) // 10)), n)
    r_res = float(np.mean(r[tail]))
    r0 = float(r[k_midship])
    dev = np.abs(r[k_midship:] - r_res)
    notes = []
    sel = np.nonzero((dev < 0.8 * abs(r0 - r_res)) & (dev > 0.2 * abs(r0 - r_res)))[0]
    if sel.size >= 3:
        tt = traj.t[k_midship:][sel]
        slope = np.polyfit(tt, np.log(dev[sel]), 1)[0]
        tau = -1.0 / slope if slope < 0 else float("nan")
    else:
        tau = float("nan")
        notes.append("decay too short to fit a time constant")
    U = float(traj.U[-1])
    return PullOutMetrics("starboard" if side > 0 else "port", math.degrees(float(traj.delta_cmd[max(k_midship - 1, 0)])),
                          L, math.degrees(r0), math.degrees(r_res), r_res * L / U, tau, tuple(notes))


@dataclass(frozen=True)
class CurrentEstimate:
    """Uniform current estimated from a turning test of at least 720° (MSC/Circ.1053 3.4.2)."""

    speed_m_s: float
    towards_deg: float
    pairs: int
    spread_m_s: float  # standard deviation of the pair estimates' magnitude

    def to_dict(self) -> dict:
        return asdict(self)


def estimate_current(traj: Trajectory, k_order: int, side: int, step_deg: float = 10.0) -> CurrentEstimate:
    """Pair the over-ground positions 360° of heading apart, from 180° of heading change on: in a steady
    turn the ship is back at the same place in the water, so the displacement over ground divided by the time
    between the pair is the current. The pair estimates are averaged.

    Raises ValueError when the run has not turned through 180° + 360°."""
    dpsi = side * (traj.psi - traj.psi[k_order])
    total = math.degrees(dpsi[-1])
    if total < 540.0 + step_deg:
        raise ValueError(f"the turn reached {total:.0f} deg of heading change; estimating the current needs at "
                         "least 720 deg (pairs 360 deg apart after 180 deg)")
    vs = []
    for a in np.arange(180.0, total - 360.0, step_deg):
        t1, k1 = crossing_time(traj.t, dpsi, side * traj.r, math.radians(a), start=k_order)
        t2, k2 = crossing_time(traj.t, dpsi, side * traj.r, math.radians(a + 360.0), start=k1)
        if k1 < 0 or k2 < 0 or k2 + 1 >= len(traj.t):
            continue
        p1, p2 = interpolate_at(traj, t1, k1), interpolate_at(traj, t2, k2)
        vs.append(((p2["x"] - p1["x"]) / (t2 - t1), (p2["y"] - p1["y"]) / (t2 - t1)))
    v = np.array(vs)
    vn, ve = v.mean(axis=0)
    return CurrentEstimate(speed_m_s=float(math.hypot(vn, ve)), towards_deg=float(math.degrees(math.atan2(ve, vn)) % 360),
                           pairs=len(vs), spread_m_s=float(np.std(np.hypot(v[:, 0], v[:, 1]))))


def trajectory_from_frame(df) -> Trajectory:
    """A Trajectory from a timeseries.csv frame (columns as written by `shipsim run`); the over-ground rates
    are taken from its xdot_m_s, ydot_m_s columns when present."""
    t = df["t_s"].to_numpy(float)
    psi = np.radians(df["psi_deg"].to_numpy(float))
    u, v = df["u_m_s"].to_numpy(float), df["v_m_s"].to_numpy(float)
    cn = ce = None
    if "xdot_m_s" in df and "ydot_m_s" in df:
        cn = df["xdot_m_s"].to_numpy(float) - (u * np.cos(psi) - v * np.sin(psi))
        ce = df["ydot_m_s"].to_numpy(float) - (u * np.sin(psi) + v * np.cos(psi))
    return Trajectory(t=t, x=df["x_m"].to_numpy(float), y=df["y_m"].to_numpy(float), psi=psi, u=u, v=v,
                      r=np.radians(df["r_deg_s"].to_numpy(float)), delta=np.radians(df["delta_deg"].to_numpy(float)),
                      delta_cmd=np.radians(df["delta_cmd_deg"].to_numpy(float)), current_n=cn, current_e=ce)
