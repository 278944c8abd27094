"""The engine runs a second vehicle topology, the two-axle wagon (``params/example_two_axle_wagon.toml``), in both
models: on perfect track at rest-like conditions every wheel carries a quarter of the wagon's weight (masses of the
parameter set, 22.5 t per axle), the model has the wagon's bodies and no bogie, and the healthy wheel is the other
wheel of the flat wheel's wheelset."""

from __future__ import annotations

import math

import pytest

from trackdamage.config import RunConfig
from trackdamage.params import load_vehicle
from trackdamage.vehicle import assemble_vehicle

G = 9.81
WAGON = "example_two_axle_wagon"
SHORT = 5.0 + 2 * math.pi * 0.46 + 0.2  # settling distance of the shipped track plus one wheel revolution


@pytest.mark.parametrize("model", ["vertical", "full"])
def test_two_axle_wagon_static_equilibrium_carries_its_weight(model):
    from trackdamage.simulation import Simulation

    p = load_vehicle(WAGON)
    vm = assemble_vehicle(p, lateral=model == "full")
    weight = (p["carbody"]["mass"] + 2 * p["wheelset"]["mass"]) * G  # by hand from the parameter set
    sim = Simulation(RunConfig(vehicle=WAGON, speed_kmh=60.0, flat_length_mm=0.0, irregularity="none",
                               distance_m=SHORT, wheel="2L"), model=model)
    labels = sim.model.dofmap.labels()
    assert "carbody.z" in labels and "wheelset2.z" in labels
    assert not any(lb.startswith(("bogie", "motor", "wheelset3")) for lb in labels)
    assert list(sim.model.wheel_names) == ["1L", "1R", "2L", "2R"]
    assert sim.static_wheel_load == pytest.approx(weight / 4, rel=1e-12)
    s = sim.run().summary
    # CoG at the centre: the same static load on every wheel, a quarter of the weight (perfect track, no flat)
    assert s["Q_static_kN"] * 1e3 == pytest.approx(weight / 4, rel=2e-3)
    assert s["Q_healthy_kN"] * 1e3 == pytest.approx(weight / 4, rel=2e-3)
    assert s["healthy_wheel"] == "2R" and vm.other_wheel(2) == 3
