"""A wheel defect written by a user, registered and run through the engine (issue 11, "done when").

A user writes the haversine flat of Ye et al. (2021), Eq. 1, as a ``radius_deviation``, registers it and runs it on
wheel 1R: the engine turns it into the wheel-centre trajectory by the generic envelope (not the built-in flat's own
table), and the impact's Q agrees with the built-in 40 mm flat's within 3 %. A second wheel defect (a polygon) on
another wheel acts on that wheel only.
"""

from __future__ import annotations

import numpy as np
import pytest

import trackdamage as td
from trackdamage.simulation import Simulation

BASE = dict(speed_kmh=60.0, distance_m=15.0, seed=2, irregularity="erri-low")


class UserEq1Flat:
    """Eq. 1 of Ye et al. (2021): a haversine flat of length ``length_mm`` (mm) on a wheel of radius R (m)."""

    def __init__(self, length_mm, wheel_radius):
        self.L, self.R = length_mm * 1e-3, wheel_radius

    def radius_deviation(self, phi):
        x = self.R * np.asarray(phi) + self.L / 2  # arc length from the flat's start (m); middle at phi = 0
        d = self.L ** 2 / (16 * self.R)
        return np.where((x >= 0) & (x <= self.L), -0.5 * d * (1 - np.cos(2 * np.pi * x / self.L)), 0.0)


@pytest.fixture(scope="module", autouse=True)
def registered():
    td.register_defect("user_eq1_flat", UserEq1Flat, replace=True)
    yield
    from trackdamage.defects.registry import unregister_defect

    unregister_defect("user_eq1_flat")


@pytest.mark.parametrize("model", ["full", "vertical"])
def test_user_eq1_flat_gives_the_builtin_flats_q_within_3_percent(model):
    builtin = Simulation(td.RunConfig(flat_length_mm=40.0, wheel="1R", **BASE), model=model).run().summary
    cfg = td.RunConfig(defects=[{"kind": "user_eq1_flat", "wheel": "1R", "length_mm": 40.0}], **BASE)
    sim = Simulation(cfg, model=model)
    # the engine uses the generic envelope of the user's radius deviation on 1R, and nothing on the other wheels
    assert list(sim.defect_tables) == ["1R"]
    user = sim.run().summary
    assert user["Q_kN"] > 1.5 * user["Q_static_kN"]  # the impact is there
    assert user["Q_kN"] == pytest.approx(builtin["Q_kN"], rel=0.03)
    assert user["Q_healthy_kN"] == pytest.approx(builtin["Q_healthy_kN"], rel=0.03)


def test_a_polygon_on_another_wheel_loads_that_wheel():
    """A 20th-order polygon of 0.3 mm on wheel 2L: its wheel's peak force grows over a round wheel's, wheel 1R's
    does not change (the evaluated wheel is 2L, then 1R)."""
    poly = [{"kind": "polygon", "wheel": "2L", "order": 20, "amplitude_mm": 0.3}]
    round_2l = Simulation(td.RunConfig(wheel="2L", **BASE), model="vertical").run().summary
    poly_2l = Simulation(td.RunConfig(wheel="2L", defects=poly, **BASE), model="vertical").run().summary
    assert poly_2l["Q_kN"] > 1.1 * round_2l["Q_kN"]
    round_1r = Simulation(td.RunConfig(wheel="1R", **BASE), model="vertical").run().summary
    poly_1r = Simulation(td.RunConfig(wheel="1R", defects=poly, **BASE), model="vertical").run().summary
    assert poly_1r["Q_kN"] == pytest.approx(round_1r["Q_kN"], rel=0.02)


def test_a_wheel_the_vehicle_does_not_have_is_one_clear_error():
    with pytest.raises(td.InputError, match="5R"):
        Simulation(td.RunConfig(wheel="5R", **BASE))


@pytest.mark.parametrize("defect", [{"kind": "eccentric", "e_mm": 1.0}, {"kind": "polygon", "order": 20,
                                                                          "amplitude_mm": 0.05}])
def test_a_defect_without_a_round_part_does_not_step_in(defect):
    """A polygon or an eccentric wheel has no round part to switch on at: it acts from t = 0, faded in with the
    irregularity (Model.set_defects, slot DEF_FADE), so its phase does not matter. Before the fade-in the switch-on
    step put an impact into the window: Q 263 against 122 kN (eccentric 1 mm at phase 0 and 90 deg), 168 against
    125 kN (polygon)."""
    base = dict(speed_kmh=60.0, distance_m=15.0, irregularity="none", model="vertical")
    q = [Simulation(td.RunConfig(defects=[{**defect, "wheel": "1R", "phase_deg": ph}], **base)).run().summary["Q_kN"]
         for ph in (0.0, 90.0)]
    assert q[0] == pytest.approx(q[1], rel=0.01)
    round_q = Simulation(td.RunConfig(**base)).run().summary["Q_kN"]
    assert round_q < q[0] < 1.1 * round_q  # a small defect, a small dynamic increment
