"""Manoeuvre files (YAML) → manoeuvre specs (see README.md for the format)."""
from __future__ import annotations

from pathlib import Path

from shipsim.errors import InputError
from shipsim.io.schema import Section, read_yaml
from shipsim.manoeuvres import TYPES, Duration, TurningCircle


def _duration(sec: Section, name: str) -> Duration:
    d = sec.section(name)
    keys = [k for k in ("duration_s", "distance_L") if d.has(k)]
    if len(keys) != 1:
        raise d.error(None, "give exactly one of 'duration_s' [s] and 'distance_L' (ship lengths at the "
                            "approach speed)", d.data)
    val = d.number(keys[0], ge=0)
    d.finish()
    return Duration(val, "s" if keys[0] == "duration_s" else "L")


def _angles(sec: Section, name: str, limit: float = 90.0) -> tuple:
    raw = sec.raw(name)
    vals = sec.number_list(name) if isinstance(raw, list) else [sec.number(name)]
    for v in vals:
        if abs(v) > limit:
            raise sec.error(name, f"rudder angles must lie within ±{limit:g} deg (positive = starboard turn)",
                            raw)
    return tuple(vals)


def parse_manoeuvre(data: dict, source: str = "<manoeuvre>", name: str | None = None):
    """Validate a manoeuvre mapping and return its spec."""
    top = Section(data, source)
    mtype = top.choice("type", list(TYPES))
    top.string("title", required=False)
    name = name or Path(source).stem
    dt = top.number("dt_s", required=False, gt=0, unit="s")
    if mtype == "turning_circle":
        rudder = _angles(top, "rudder_deg")
        if any(r == 0 for r in rudder):
            raise top.error("rudder_deg", "a turning circle needs a non-zero rudder angle", list(rudder))
        approach = _duration(top, "approach")
        stop = top.section("stop")
        change = stop.number("heading_change_deg", gt=0, unit="deg")
        maxd = _duration(stop, "max_duration")
        stop.finish()
        spec = TurningCircle(name=name, rudder_deg=rudder, approach=approach, stop_heading_change_deg=change,
                             max_duration=maxd, dt_s=dt)
    else:  # pragma: no cover - TYPES and this dispatch grow together
        raise InputError(f"type {mtype!r} has no parser", source=source, key="type")
    top.finish()
    return spec


def load_manoeuvre(path: str | Path):
    """Read and validate a manoeuvre file."""
    return parse_manoeuvre(read_yaml(path), source=str(path), name=Path(path).stem)
