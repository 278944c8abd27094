"""Longitudinal creep in the engine: a traction torque against the rigid-body balance + FASTSIM inverted here."""

from __future__ import annotations

import functools

import math
import pathlib

import numpy as np
import pytest
from scipy.optimize import brentq

from trackdamage.config import RunConfig
from trackdamage.contact.fastsim import fastsim_py
from trackdamage.params import __file__ as params_init
from trackdamage.simulation import Simulation as _Simulation

# These tests validate engine I, the vertical-longitudinal model (model="vertical"); engine II (the default
# full model) has its own tests in tests/regression/test_engine2_*.py and tests/unit/test_lateral_*.py.
Simulation = functools.partial(_Simulation, model="vertical")


PARAMS = pathlib.Path(params_init).parent


def test_traction_torque_creep_force_and_creepage(tmp_path):
    """A constant axle torque T on every axle, straight perfect track.

    Reference (Newton's laws for the whole vehicle moving as one rigid body in x at acceleration a, plus each
    wheelset's spin): 8 Fx = M a and J a / R = T - 2 R Fx  =>  Fx = T / (2R + 8 J / (M R)). The creepage is then
    the one at which FASTSIM (pure-Python, called here directly) gives that Fx at the wheel's mean load, and
    Tgamma = |Fx xi| (Eq. 5, longitudinal part).
    """
    T = 10.0e3
    p = tmp_path / "traction.toml"
    p.write_text((PARAMS / "ye2021_bobo_locomotive.toml").read_text().replace("torque = 0.0", f"torque = {T}"))
    sim = Simulation(RunConfig(speed_kmh=90, flat_length_mm=0, irregularity="none", vehicle=str(p), distance_m=60))
    res = sim.run()
    h = res.histories
    n = len(h.t) // 2
    M = 61882 + 2 * 4698.5 + 4 * 3562 + 4 * 3068
    J, R = 573.0, 0.625
    Fx_ref = T / (2 * R + 8 * J / (M * R))
    w = sim.wheel_index
    assert h.output("Fx")[n:, w].mean() == pytest.approx(Fx_ref, rel=2e-3)
    cp = sim.contact
    N = h.output("Q")[n:, w].mean()
    s = (N / cp.N0) ** (1 / 3)
    a, b = cp.a0 * s, cp.b0 * s
    xi_ref = brentq(lambda x: fastsim_py(a, b, N, x, 0, 0, 0.35, cp.G, cp.C11, cp.C22, cp.C23, 10, 10, True)[0] - Fx_ref,
                    -0.05, 0.0)
    assert xi_ref < 0  # traction: the wheel turns faster than it rolls
    assert h.output("xi")[n:, w].mean() == pytest.approx(xi_ref, rel=5e-3)
    assert res.dataset["tgamma"].values[n:, w].mean() == pytest.approx(abs(Fx_ref * xi_ref), rel=1e-2)


def test_tabulated_fastsim_equals_direct_calls():
    """The kernel's FASTSIM law tabulated on eps (self-similar for pure longitudinal creep) vs FASTSIM called at
    every evaluation: same Q and Tgamma over a 40 mm / 60 km/h impact."""
    cfg = RunConfig(speed_kmh=60, flat_length_mm=40, irregularity="none", distance_m=5 + 2 * 2 * math.pi * 0.625 + 0.2)
    a = Simulation(cfg, creep_mode="table").run().summary
    b = Simulation(cfg, creep_mode="direct").run().summary
    assert a["Q_kN"] == pytest.approx(b["Q_kN"], rel=1e-4)
    assert a["Tgamma_J_per_m"] == pytest.approx(b["Tgamma_J_per_m"], rel=1e-2)
    assert a["Tgamma_J_per_m"] > 0
