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
