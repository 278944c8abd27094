"""The post-processing layer (issue 11): a pure function of the solver's histories and the run's context.

A short run of each model (12 m, 40 mm flat, ERRI low, 60 km/h): ``summarize`` / ``to_dataset`` of its histories and
``Simulation.run_context()`` give the run's own summary and Dataset again (the post-processing holds no hidden state),
every key is in the schema, the Dataset carries the units, and bad histories or contexts are refused. (Before the
layer was wired into ``Simulation`` this test compared it with the engine's former built-in summary, key for key and
bit for bit; the golden runs, tests/regression/test_golden_runs.py, now guard the numbers.)
"""

import json
import math

import numpy as np
import pytest
import xarray as xr

from trackdamage import RunConfig
from trackdamage.postprocess.dataset import UNITS_ATTRIBUTE, to_dataset
from trackdamage.postprocess.schema import RunSummary, keys_for, unit
from trackdamage.postprocess.summary import summarize
from trackdamage.simulation import Simulation


# -----------------------------------------------------------------------------------------------------------------
@pytest.fixture(scope="module", params=["full", "vertical"])
def run(request):
    cfg = RunConfig(model=request.param, distance_m=12.0, flat_length_mm=40.0, irregularity="erri-low",
                    speed_kmh=60.0)
    sim = Simulation(cfg)
    res = sim.run()
    return sim, res, res.histories, sim.run_context()


def identical(a, b) -> bool:
    """Same type and value, NaN equal to NaN, mappings key by key in the same order."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return list(a) == list(b) and all(identical(a[k], b[k]) for k in a)
    if isinstance(a, float) and math.isnan(a):
        return math.isnan(b)
    return a == b


def test_summary_is_a_pure_function_of_histories_and_context(run):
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


def test_dataset_is_the_runs_own_with_the_units_attribute(run):
    sim, res, h, ctx = run
    summary = summarize(h, ctx, res.summary["wall_s"])
    ds = to_dataset(h, ctx, summary)
    units = json.loads(ds.attrs[UNITS_ATTRIBUTE])
    scalar = [k for k, v in summary.items() if not isinstance(v, dict)]
    assert list(units) == scalar and all(units[k] == unit(k) for k in scalar)
    assert units["Q_kN"] == "kN" and units["R_cf"] == "1e-5 per axle passage"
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
    with pytest.raises(InputError, match="gauge_change"):
        dataclasses.replace(ctx, lateral=True, gauge_change=None)
    assert ctx.wheel == ctx.config.wheel and ctx.healthy_wheel != ctx.wheel
