"""Polynomial (Abkowitz-type) hull force model with declared conventions.

The hull force is a sum of monomials in the nondimensional motion variables

    u' = (u − U0)/U,  v' = v/U,  r' = r·L/U,  δ_set = s·δ   with U = sqrt(u² + v²) (instantaneous speed),

where s = +1 when the derivative set's positive δ turns the ship to starboard and s = −1 when it turns it to
port. Each coefficient multiplies its monomial directly (``factorials: absorbed``) or is the partial
derivative, so the engine divides by a!·b!·c!·d! (``factorials: explicit``). Forces are made dimensional with
½ρU²·L·A and the moment with ½ρU²·L²·A, where A = L on the ``L2`` basis (SNAME prime system I) and A = T on the
``LT`` basis (IIHR).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shipsim.model.base import Kinematics
from shipsim.model.derivatives import Acceleration, Monomial

BASES = ("L2", "LT")
FACTORIALS = ("explicit", "absorbed")
RIGID_BODY = ("added_by_engine", "in_coefficients")
RUDDER_SIGNS = ("positive_to_starboard", "positive_to_port")


def basis_area(basis: str, L: float, T: float) -> float:
    """Reference area L·A of the basis [m²]: L² for 'L2', L·T for 'LT'."""
    if basis == "L2":
        return L * L
    if basis == "LT":
        return L * T
    raise ValueError(f"basis must be one of {BASES}, got {basis!r}")


@dataclass(frozen=True)
class PolynomialHull:
    """Hull forces from a derivative set.

    Parameters
    ----------
    terms : tuple of (Monomial, float)
        Polynomial terms and their coefficients as written in the file [-].
    accelerations : tuple of (Acceleration, float)
        Acceleration derivatives (nondimensional on the same basis) [-].
    basis : str
        'L2' or 'LT'.
    factorials : str
        'explicit' or 'absorbed'.
    rudder_sign : str
        'positive_to_starboard' or 'positive_to_port' (which way the set's positive δ turns the ship).
    L : float
        Length between perpendiculars [m].
    T : float
        Draft used by the LT basis [m].
    rho : float
        Water density [kg/m³].
    U0 : float
        Reference speed of the set; u' is measured from it [m/s].
    """

    terms: tuple
    accelerations: tuple
    basis: str
    factorials: str
    rudder_sign: str
    L: float
    T: float
    rho: float
    U0: float

    def __post_init__(self):
        area = basis_area(self.basis, self.L, self.T)
        compiled = {"X": [], "Y": [], "N": []}
        for mono, value in self.terms:
            coef = value / mono.factorial if self.factorials == "explicit" else value
            compiled[mono.force].append((coef, mono.exponents))
        object.__setattr__(self, "_compiled", {k: tuple(v) for k, v in compiled.items()})
        object.__setattr__(self, "_area", area)
        object.__setattr__(self, "_sign", 1.0 if self.rudder_sign == "positive_to_starboard" else -1.0)
        maxexp = [0, 0, 0, 0]
        for mono, _ in self.terms:
            maxexp = [max(a, b) for a, b in zip(maxexp, mono.exponents)]
        object.__setattr__(self, "_maxexp", tuple(maxexp))

    @property
    def half_rho_area(self) -> float:
        """½ρ·L·A [kg/m]: multiplied by U² gives the force scale [N]."""
        return 0.5 * self.rho * self._area

    def coefficient(self, name_force: str, exponents: tuple[int, int, int, int]) -> float:
        """The absorbed-factorial coefficient of one monomial (0 when absent) [-]."""
        return sum(c for c, e in self._compiled[name_force] if e == tuple(exponents))

    def added_mass(self) -> np.ndarray:
        """Dimensional added-mass matrix −[[Xu̇, Xv̇, Xṙ], [Yu̇, …], [Nu̇, …]] [kg, kg·m, kg·m²]."""
        A = np.zeros((3, 3))
        rows = {"X": 0, "Y": 1, "N": 2}
        cols = {"u": 0, "v": 1, "r": 2}
        base = 0.5 * self.rho * self.L * self._area  # ½ρ L² A : mass scale
        for acc, value in self.accelerations:
            scale = base * self.L ** ((acc.force == "N") + (acc.variable == "r"))
            A[rows[acc.force], cols[acc.variable]] -= value * scale
        return A

    def nondimensional(self, kin: Kinematics):
        """Nondimensional hull forces (X', Y', N') on the file's basis, each of shape (N,) [-]."""
        U = kin.U
        vals = ((kin.u - self.U0) / U, kin.v / U, kin.r * self.L / U, self._sign * kin.delta)
        powers = []
        for var, emax in zip(vals, self._maxexp):
            p = [None, var]
            for _ in range(2, emax + 1):
                p.append(p[-1] * var)
            powers.append(p)
        out = []
        for force in ("X", "Y", "N"):
            acc = np.zeros_like(U)
            for coef, exps in self._compiled[force]:
                term = None
                for p, e in zip(powers, exps):
                    if e:
                        term = p[e] if term is None else term * p[e]
                acc = acc + (coef if term is None else coef * term)
            out.append(acc)
        # a set whose positive δ turns to port: its Y, N are already in ship axes; only δ was flipped.
        return out[0], out[1], out[2]

    def forces(self, kin: Kinematics):
        """Dimensional hull forces X [N], Y [N] and yaw moment N [N·m] about midship."""
        Xp, Yp, Np = self.nondimensional(kin)
        q = self.half_rho_area * kin.U * kin.U
        return Xp * q, Yp * q, Np * q * self.L
