"""Pieces shared by every manoeuvre."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Duration:
    """A time given either in seconds or in ship lengths travelled at the approach speed.

    Parameters
    ----------
    value : float
        The amount [s] or [L].
    unit : str
        's' (seconds) or 'L' (ship lengths: value·L/U0 seconds).
    """

    value: float
    unit: str

    def seconds(self, L: float, U0: float) -> float:
        """The duration [s] for a ship of length L [m] at approach speed U0 [m/s]."""
        return self.value if self.unit == "s" else self.value * L / U0

    def __str__(self) -> str:
        return f"{self.value:g} s" if self.unit == "s" else f"{self.value:g} L/U0"


FOREVER = 1 << 30  # steady_steps of a command that no longer changes


def steps_to_order(k: int, n_order: int) -> int:
    """steady_steps of a controller whose command is zero up to step n_order (where controls() records the
    heading) and steady after it: the steps left before the order, then FOREVER."""
    return n_order - k if k < n_order else FOREVER


class CompositeController:
    """Several manoeuvres' controllers as one, so different manoeuvres integrate as one batch.

    Run i of the batch belongs to the sub-controller whose block [offset, offset + size) holds i; each
    sub-controller sees its own local run indices.

    Parameters
    ----------
    parts : list of (controller, size)
        The controllers and how many runs each has, in batch order.
    """

    def __init__(self, parts):
        self.parts = []
        off = 0
        for ctrl, size in parts:
            self.parts.append((ctrl, off, size))
            off += size
        self.n = off
        if all(hasattr(c, "steady_steps") and hasattr(c, "stop_many")
               and (not hasattr(c, "event_time") or hasattr(c, "first_event")) for c, _, _ in self.parts):
            self.steady_steps = self._steady_steps  # several steps per engine call, if every part allows it
            self.stop_many = self._stop_many
            self.first_event = self._first_event

    def _steady_steps(self, t, idx) -> int:
        return min((int(c.steady_steps(t, local)) for c, _, local in self._split(idx)), default=FOREVER)

    def _stop_many(self, ts, Xs, idx):
        import numpy as np

        out = np.zeros((len(ts), len(idx)), bool)
        for ctrl, mask, local in self._split(idx):
            out[:, mask] = ctrl.stop_many(ts, Xs[:, mask], local)
        return out

    def _first_event(self, t0, X0, ts, Xs, idx) -> int:
        return min((int(c.first_event(t0, X0[mask], ts, Xs[:, mask], local))
                    for c, mask, local in self._split(idx) if hasattr(c, "event_time")), default=len(ts))

    def _split(self, idx):
        for ctrl, off, size in self.parts:
            mask = (idx >= off) & (idx < off + size)
            if mask.any():
                yield ctrl, mask, idx[mask] - off

    def controls(self, t, X, idx):
        import numpy as np

        out = np.zeros(len(idx))
        for ctrl, mask, local in self._split(idx):
            out[mask] = np.asarray(ctrl.controls(t, X[mask], local), float).reshape(-1)
        return out

    def stop(self, t, X, idx):
        import numpy as np

        out = np.zeros(len(idx), bool)
        for ctrl, mask, local in self._split(idx):
            out[mask] = ctrl.stop(t, X[mask], local)
        return out

    def event_time(self, t0, X0, t1, X1, idx):
        import numpy as np

        out = np.full(len(idx), np.nan)
        for ctrl, mask, local in self._split(idx):
            if hasattr(ctrl, "event_time"):
                out[mask] = ctrl.event_time(t0, X0[mask], t1, X1[mask], local)
        return out

    def on_event(self, te, Xe, idx):
        import numpy as np

        out = np.zeros(len(idx))
        for ctrl, mask, local in self._split(idx):
            out[mask] = np.asarray(ctrl.on_event(te[mask], Xe[mask], local), float).reshape(-1)
        return out
