"""The wheel flat in the engine: impact period (rolling kinematics) and the low-speed force vs Jenkins' P2."""

from __future__ import annotations

import functools

import math

import numpy as np
import pytest
from scipy.signal import find_peaks

from trackdamage.config import RunConfig
from trackdamage.defects import equivalent_dip_angle, jenkins_p2
from trackdamage.simulation import Simulation as _Simulation
from trackdamage.track import rail_point_stiffness
from trackdamage.params import load_track

# These tests validate engine I, the vertical-longitudinal model (model="vertical"); engine II (the default
# full model) has its own tests in tests/regression/test_engine2_*.py and tests/unit/test_lateral_*.py.
Simulation = functools.partial(_Simulation, model="vertical")


R = 0.625


def _run(v, L, rotations=3, **kw):
    d = 5.0 + rotations * 2 * math.pi * R + 0.3
    sim = Simulation(RunConfig(speed_kmh=v, flat_length_mm=L, distance_m=d, irregularity="none", **kw))
    return sim, sim.run()


def test_impact_period_equals_rotation_period():
    """Rolling kinematics: the flat returns to the rail every 2 pi R / V (Table A1: R = 0.625 m)."""
    v = 60.0
    sim, res = _run(v, 20.0, rotations=4)
    h = res.histories
    N = h.recorded("Q")[:, sim.wheel_index]
    P0 = sim.static_wheel_load
    pk, _ = find_peaks(N, height=P0 + 0.5 * (N.max() - P0), distance=int(0.5 * 2 * math.pi * R / (v / 3.6) / sim.dt))
    assert len(pk) >= 4
    periods = np.diff(h.t_full[pk])
    np.testing.assert_allclose(periods, 2 * math.pi * R / (v / 3.6), rtol=2e-3)
    # the first impact comes half a revolution after the settling distance (documented placement)
    assert h.t_full[pk[0]] * v / 3.6 == pytest.approx(5.0 + math.pi * R, abs=0.05)
    # the other wheel of the wheelset sees no impact
    other = h.recorded("Q")[:, sim.wheel_index - 1]
    assert other.max() < P0 + 0.3 * (N.max() - P0)


@pytest.mark.parametrize("v,L", [(10.0, 20.0), (10.0, 40.0), (20.0, 20.0), (20.0, 40.0)])
def test_low_speed_force_increment_near_jenkins_p2(v, L):
    """Jenkins et al. (1974) P2 with the equivalent dip angle 2 alpha = pi L / (8 R) of the haversine flat
    (physics notes §5.2), unsprung mass per wheel = half (wheelset + unsprung half of the axle-hung motor), track
    stiffness = moving-track rail point stiffness, track mass = rail + half sleeper, undamped.

    Jenkins' formula is an estimate (a sustained slope change at a dipped joint, one P2 mode); the engine resolves
    the flat's finite length, the P1 contact mode and the track damping, so agreement within 35 % is what is asked at
    low speed (continuous contact). Above ~30 km/h they part (see the report / test below).
    """
    sim, res = _run(v, L)
    s = res.summary
    P0 = s["Q_healthy_kN"] * 1e3
    assert np.min(res.histories.recorded("Q")[:, sim.wheel_index]) > 0  # continuous contact
    m_u = 0.5 * (3562 + 0.5 * 3068)
    kt = rail_point_stiffness(load_track())
    p2 = jenkins_p2(P0, equivalent_dip_angle(L * 1e-3, R), v / 3.6, m_u, kt, 0.0, 165.0 + 0.5 * 330.0)
    ratio = (s["Q_kN"] * 1e3 - P0) / (p2 - P0)
    assert 0.9 < ratio < 1.35, ratio


def test_short_flat_at_speed_falls_below_jenkins():
    """Where they part: a 10 mm flat at 90 km/h passes in 0.4 ms, far shorter than the P2 period (~40 ms): the
    unsprung mass cannot follow the dip, so the force increment is well below Jenkins' sustained-dip P2."""
    v, L = 90.0, 10.0
    sim, res = _run(v, L)
    s = res.summary
    P0 = s["Q_healthy_kN"] * 1e3
    m_u = 0.5 * (3562 + 0.5 * 3068)
    p2 = jenkins_p2(P0, equivalent_dip_angle(L * 1e-3, R), v / 3.6, m_u, rail_point_stiffness(load_track()), 0.0, 330.0)
    assert s["Q_kN"] * 1e3 - P0 < 0.5 * (p2 - P0)
