"""What every force component sees and returns.

A component is an object with ``forces(kin) -> (X, Y, N)`` giving dimensional forces [N] and moment [N·m]
about the body origin (midship), for arrays of states. Components never integrate and never print.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Kinematics:
    """Body-frame motion of N runs at once (each field has shape (N,)).

    Attributes
    ----------
    u : ndarray
        Surge velocity of the origin [m/s] (total, not the perturbation).
    v : ndarray
        Sway velocity of the origin, positive to starboard [m/s].
    r : ndarray
        Yaw rate, positive to starboard [rad/s].
    delta : ndarray
        Rudder angle, positive = starboard turn (user convention) [rad].
    U : ndarray
        Speed sqrt(u² + v²) [m/s].
    """

    u: np.ndarray
    v: np.ndarray
    r: np.ndarray
    delta: np.ndarray
    U: np.ndarray
