"""The post-processing layer reproduces today's engine summary and Dataset exactly (issue 11), for both models.

A short run of each model (12 m, 40 mm flat, ERRI low, 60 km/h) goes through today's ``Simulation``; its histories
and attributes are converted into the layer's ``Histories`` and ``RunContext`` by the adapter below (to be deleted
when ``Simulation`` builds them itself), and ``summarize`` / ``to_dataset`` must give the same keys in the same order
with bit-identical values, and an identical Dataset but for the added ``summary_units`` attribute.
"""

import json
import math

import numpy as np
import pytest
import xarray as xr

from trackdamage import RunConfig
from trackdamage.postprocess.dataset import UNITS_ATTRIBUTE, to_dataset
from trackdamage.postprocess.histories import (FULL_OUTPUTS, FULL_RECORD, VERTICAL_OUTPUTS, VERTICAL_RECORD,
                                               Histories, RunContext, dof_units)
from trackdamage.postprocess.schema import RunSummary, keys_for, unit
from trackdamage.postprocess.summary import summarize
from trackdamage.simulation import ENGINE_VERSION, Simulation


# --- the adapter from today's Simulation (deleted when Simulation builds Histories and RunContext itself) ---------
def histories_of(sim, h) -> Histories:
    if sim.model_name == "full":
        return Histories(h.t, h.q, h.w, FULL_OUTPUTS, h.t_full, h.full, FULL_RECORD)
    w = np.stack([h.N, np.abs(h.Fx * h.xi), h.Fx, h.xi, h.delta], axis=-1)
    return Histories(h.t, h.q, w, VERTICAL_OUTPUTS, h.t_full, np.stack([h.N_full, h.tg_full], axis=-1),
                     VERTICAL_RECORD)


def context_of(sim) -> RunContext:
    cfg, m = sim.config, sim.model
    names = list(m.wheel_names)
    torque = sim.vehicle["drive"]["torque"] if cfg.axle_torque_kNm is None else cfg.axle_torque_kNm * 1e3
    return RunContext(
        model=sim.model_name, config=cfg, wheel_names=names,
        wheelsets=[(i, i + 1) for i in range(0, len(names), 2)],
        wheelset_names=[f"wheelset{j + 1}" for j in range(len(names) // 2)],
        wheel_index=sim.wheel_index, healthy_wheel_index=sim._healthy_wheel_index(), dt=sim.dt, speed=sim.speed,
        wheel_radius=sim.wheel_radius, settling=sim.settling, static_wheel_load=sim.static_wheel_load,
        axle_torque=torque, n_steps=sim.n_steps, q_static=sim.q_static, dof_labels=m.dofmap.labels(),
        dof_units=dof_units(d for _, d in m.dofmap.entries),
        gauge_change=sim._gauge_change if sim.model_name == "full" else None, engine_version=ENGINE_VERSION)


# -----------------------------------------------------------------------------------------------------------------
@pytest.fixture(scope="module", params=["full", "vertical"])
def run(request):
    cfg = RunConfig(model=request.param, distance_m=12.0, flat_length_mm=40.0, irregularity="erri-low",
                    speed_kmh=60.0)
    sim = Simulation(cfg)
    res = sim.run()
    return sim, res, histories_of(sim, res.histories), context_of(sim)


def identical(a, b) -> bool:
    """Same type and value, NaN equal to NaN, mappings key by key in the same order."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return list(a) == list(b) and all(identical(a[k], b[k]) for k in a)
    if isinstance(a, float) and math.isnan(a):
        return math.isnan(b)
    return a == b


def test_summary_is_todays_key_for_key(run):
    sim, res, h, ctx = run
    new = summarize(h, ctx, res.summary["wall_s"])
    assert list(new) == list(res.summary)
    bad = [k for k in res.summary if not identical(new[k], res.summary[k])]
    assert not bad, {k: (res.summary[k], new[k]) for k in bad}


def test_summary_runs_at_least_one_revolution_with_a_flat_impact(run):
    _, res, h, ctx = run
    new = summarize(h, ctx, 0.0)
    assert new["k_rotations"] >= 1 and new["Q_kN"] > 1.5 * new["Q_static_kN"]  # the 40 mm flat's impact
    assert new["wall_s"] == 0.0


def test_dataset_is_todays_but_for_the_units_attribute(run):
    sim, res, h, ctx = run
    summary = summarize(h, ctx, res.summary["wall_s"])
    ds = to_dataset(h, ctx, summary)
    units = json.loads(ds.attrs[UNITS_ATTRIBUTE])
    scalar = [k for k, v in summary.items() if not isinstance(v, dict)]
    assert list(units) == scalar and all(units[k] == unit(k) for k in scalar)
    assert units["Q_kN"] == "kN" and units["R_cf"] == "1e-5 per axle passage"
    del ds.attrs[UNITS_ATTRIBUTE]
    xr.testing.assert_identical(ds, res.dataset)
    assert list(ds.data_vars) == list(res.dataset.data_vars) and list(ds.attrs) == list(res.dataset.attrs)


def test_every_key_of_a_run_is_in_the_schema_and_vice_versa(run):
    sim, res, _, _ = run
    assert set(res.summary) == set(keys_for(sim.model_name))
    s = RunSummary.from_dict(res.summary)
    assert s.model == sim.model_name and s.as_dict().keys() == res.summary.keys()
    assert identical(s.as_dict(), res.summary)


def test_dataset_round_trips_through_netcdf_with_its_units(run, tmp_path):
    from trackdamage.simulation import write_netcdf

    _, res, h, ctx = run
    ds = to_dataset(h, ctx, summarize(h, ctx, 1.0))
    write_netcdf(ds, tmp_path / "run.nc")
    with xr.open_dataset(tmp_path / "run.nc") as back:
        key = "gauge_widening_mm" if ctx.model == "full" else "T_s"
        assert json.loads(back.attrs[UNITS_ATTRIBUTE])[key] == unit(key) == ("mm" if ctx.model == "full" else "N^1.21")
        assert back.attrs["Q_kN"] == ds.attrs["Q_kN"]


def test_histories_and_context_refuse_bad_input(run):
    import dataclasses

    from trackdamage.errors import InputError

    _, _, h, ctx = run
    assert h.output("Q").shape == (h.t.size, len(ctx.wheel_names))
    assert h.recorded("tgamma").shape == (h.t_full.size, len(ctx.wheel_names))
    with pytest.raises(InputError, match="'bogus'"):
        h.output("bogus")
    with pytest.raises(InputError, match="'Fx'"):
        h.recorded("Fx")  # decimated only, never recorded per step
    with pytest.raises(InputError, match="'hybrid'"):
        dataclasses.replace(ctx, model="hybrid")
    with pytest.raises(InputError, match="gauge_change"):
        dataclasses.replace(ctx, model="full", gauge_change=None)
    assert ctx.wheel == ctx.config.wheel and ctx.healthy_wheel != ctx.wheel
