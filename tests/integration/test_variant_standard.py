"""The standard model test: every registered model variant passes it (in the style of PyBaMM's standard model
tests); a new variant inherits it by being registered.

For each variant (:func:`trackdamage.solver.variants.variant_names`):

* its declaration is complete: slot tables without duplicates, the common slots first, the recorded outputs among
  its outputs, a DELTA output (the stepper's penetration guard), its layout rows known to the layout module;
* static equilibrium: the vertical wheel forces carry the vehicle's weight (Table A1 masses) and the residual
  vanishes;
* dt convergence: Q, T_s and Tgamma of a 40 mm flat at 60 km/h change little when dt is halved;
* the compiled kernel and stepper agree with their pure-Python twins to round-off through a flat impact;
* the summary has exactly the schema's keys for the variant (:mod:`trackdamage.postprocess.schema`);
* determinism: the same configuration twice gives identical numbers.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from trackdamage import RunConfig
from trackdamage.postprocess.schema import keys_for
from trackdamage.simulation import Simulation
from trackdamage.solver import integrate
from trackdamage.solver.equilibrium import static_residual
from trackdamage.solver.slots import COMMON_FLOATS, COMMON_INTS, COMMON_WHEEL_FLOATS, COMMON_WHEEL_INTS
from trackdamage.solver.variants import get_variant, variant_names
from trackdamage.track.layout import ROWS
from trackdamage.vehicle import vehicle_mass

VARIANTS = variant_names()
SHORT = 12.0


@pytest.fixture(scope="module", params=VARIANTS)
def variant(request):
    return get_variant(request.param)


def _run(variant, **kw):
    cfg = dict(speed_kmh=60.0, flat_length_mm=40.0, distance_m=SHORT, seed=1, irregularity="erri-low")
    cfg.update(kw)
    return Simulation(RunConfig(**cfg), model=variant.name)


def test_declaration_is_complete(variant):
    for table, common in ((variant.floats, COMMON_FLOATS), (variant.ints, COMMON_INTS),
                          (variant.wheel_ints, COMMON_WHEEL_INTS), (variant.wheel_floats, COMMON_WHEEL_FLOATS)):
        assert table.names[:len(common)] == common.names  # the builder sets the common slots by these names
        assert all(s.unit and s.meaning for s in table.slots)
    assert "DELTA" in variant.outputs.names
    assert len(variant.output_names) == len(variant.outputs)
    assert all(col in variant.outputs.names for col, _ in variant.record)
    assert set(variant.layout_rows) <= set(ROWS)
    kernel = variant.kernel()
    assert kernel.NP == len(variant.floats) and kernel.NOUT == len(variant.outputs)


def test_static_equilibrium_carries_the_weight(variant):
    sim = _run(variant, irregularity="none", flat_length_mm=0.0)
    q0 = sim.static_equilibrium()
    weight = vehicle_mass(sim.vehicle) * 9.81
    m = sim.model
    m.set(CREEP_ON=0)
    assert np.max(np.abs(static_residual(m, q0))) < 1e-6 * weight
    from trackdamage.solver.variants.full_diagnostics import wheel_outputs

    w = wheel_outputs(m, q0, np.zeros(m.ndof), 0.0)
    assert w[:, variant.outputs.index("Q")].sum() == pytest.approx(weight, rel=1e-6)


def test_dt_convergence(variant):
    """Halving dt changes the impact's Q and T_s by < 0.5 % and the wear number's revolution peak by < 5 %
    (the full model's Tgamma peak converges more slowly through the impact: tests/regression, README)."""
    a = _run(variant).run().summary
    b = _run(variant, dt_ms=0.025).run().summary
    assert b["Q_kN"] == pytest.approx(a["Q_kN"], rel=5e-3)
    assert b["T_s"] == pytest.approx(a["T_s"], rel=5e-3)
    assert b["Tgamma_mean_J_per_m"] == pytest.approx(a["Tgamma_mean_J_per_m"], rel=5e-2)
    assert a["Q_kN"] > 1.5 * a["Q_static_kN"]  # the record does contain the flat's impact


def test_compiled_matches_pure_python_twin(variant):
    sim = _run(variant, irregularity="erri-high")
    m = sim.model
    m.set(NX=6, NY=6, DEF_ON=0.0, DEF_PHASE=-sim.speed * 2.0e-3 - sim.flat.half_width)  # impact 2 ms in
    q0 = sim.static_equilibrium()
    v0 = sim.initial_velocity(q0)
    n = 120  # 6 ms
    a = integrate(m, q0, v0, n, sim.dt)
    b = integrate(m, q0, v0, n, sim.dt, pure_python=True)
    Q = a.recorded("Q")
    assert Q[:, sim.wheel_index].max() > 1.3 * sim.static_wheel_load  # the span contains the impact
    np.testing.assert_allclose(b.full, a.full, rtol=0, atol=1e-9 * np.abs(a.full).max())
    np.testing.assert_allclose(b.q, a.q, rtol=0, atol=1e-12)


def test_summary_has_the_schema_keys_and_is_deterministic(variant):
    a = _run(variant).run().summary
    b = _run(variant).run().summary
    kind = "full" if variant.lateral else "vertical"
    assert set(a) == set(keys_for(kind))
    assert a["model"] == variant.name
    for k, v in a.items():
        if k == "wall_s":
            continue
        if isinstance(v, float) and math.isnan(v):
            assert math.isnan(b[k])
        else:
            assert b[k] == v, k
