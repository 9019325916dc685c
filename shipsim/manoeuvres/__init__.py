"""Manoeuvres: rudder commands and stop rules (no forces). Each type has a frozen spec and a controller."""
from shipsim.manoeuvres.base import Duration
from shipsim.manoeuvres.spiral import DirectSpiral, PullOut, ReverseSpiral, SteadyRule
from shipsim.manoeuvres.turning import InitialTurning, TurningCircle, TurningController
from shipsim.manoeuvres.zigzag import ZigZag, ZigZagController

TYPES = {"turning_circle": TurningCircle, "initial_turning": InitialTurning, "zigzag": ZigZag,
         "spiral": DirectSpiral, "reverse_spiral": ReverseSpiral, "pull_out": PullOut}

__all__ = ["Duration", "TurningCircle", "TurningController", "InitialTurning", "ZigZag", "ZigZagController",
           "DirectSpiral", "ReverseSpiral", "PullOut", "SteadyRule", "TYPES"]
