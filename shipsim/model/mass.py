"""Rigid-body mass matrix and its assembly with added mass (3 DOF, origin at midship)."""
from __future__ import annotations

import numpy as np


def rigid_body_mass_matrix(m: float, x_G: float, I_z: float) -> np.ndarray:
    """M_RB = [[m, 0, 0], [0, m, m·x_G], [0, m·x_G, I_z]].

    Parameters
    ----------
    m : float
        Mass [kg].
    x_G : float
        Longitudinal centre of gravity, positive forward of midship [m].
    I_z : float
        Yaw moment of inertia about the origin (midship) [kg·m²].
    """
    return np.array([[m, 0.0, 0.0], [0.0, m, m * x_G], [0.0, m * x_G, I_z]])


def rigid_body_coriolis(m: float, x_G: float, u, v, r):
    """Rigid-body Coriolis–centripetal forces moved to the right-hand side [N, N, N·m].

    From m(u̇ − v r − x_G r²) = X, m(v̇ + u r + x_G ṙ) = Y, I_z ṙ + m x_G (v̇ + u r) = N.
    """
    return m * (v * r + x_G * r * r), -m * u * r, -m * x_G * u * r
