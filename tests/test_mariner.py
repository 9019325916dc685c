"""Mariner (Chislett & Strøm-Tejsen 1965, shared/data/mariner.md): the spine's first check."""
import math

import pytest

from shipsim import simulate
from oracles import mariner_reference as ref
from conftest import turning


@pytest.fixture(scope="module")
def port_turn(mariner):
    return simulate.run(mariner, turning([-35.0], approach_s=100, change=400, max_s=1500))


def test_port_turn_matches_independent_reference(port_turn):
    """35° port turn after a 100 s zero-rudder approach, default step, against tests/oracles/mariner_reference
    (the data-sheet equations written out independently, DOP853 rtol 1e-10, event-located figures).
    Tolerance 1e-5 relative (RK4 at the default step; the figures agree to about 1e-6)."""
    m = port_turn.runs[0].metrics
    r = ref.turning_circle(-35.0, approach_s=100.0)
    print("shipsim:", m.advance_m, m.transfer_m, m.tactical_diameter_m, "reference:", r)
    assert m.t_order_s == pytest.approx(100.0, abs=1e-9)
    for key in ("advance_m", "transfer_m", "tactical_diameter_m", "time_to_90_s", "time_to_180_s"):
        assert getattr(m, key) == pytest.approx(r[key], rel=1e-5), key
    # the heading had already drifted to starboard at the order (propeller asymmetry): measured from there
    assert r["psi_order_deg"] > 1.0
    assert math.degrees(port_turn.runs[0].trajectory.psi[port_turn.runs[0].k_order]) == pytest.approx(
        r["psi_order_deg"], rel=1e-6)


def test_port_and_starboard_differ_by_the_asymmetry(mariner):
    res = simulate.run(mariner, turning([35.0, -35.0], approach_s=100, change=400, max_s=1500))
    stbd, port = (r.metrics for r in res.runs)
    # the ship's own tendency to turn to starboard makes the starboard turn tighter
    assert stbd.tactical_diameter_m < port.tactical_diameter_m
    assert stbd.tactical_diameter_m == pytest.approx(ref.turning_circle(35.0)["tactical_diameter_m"], rel=1e-5)
