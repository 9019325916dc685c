"""Manoeuvres: rudder commands and stop rules (no forces). Each type has a frozen spec and a controller."""
from shipsim.manoeuvres.base import Duration
from shipsim.manoeuvres.turning import TurningCircle, TurningController

TYPES = {"turning_circle": TurningCircle}

__all__ = ["Duration", "TurningCircle", "TurningController", "TYPES"]
