"""Wheel defects as registered parts: the registry, DefectTable, RunConfig.defects, defect_tables, campaign keys.

References: the registry's own protocol (module docstring of trackdamage.defects.registry), the WheelFlat table (the
engine's flat before the registry, which a lone built-in flat must reproduce bit for bit), the kernel's
``interp_periodic`` (pure-Python twin) and run ids computed on the code before RunConfig had ``defects``.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import trackdamage
from trackdamage.campaign.config import CampaignConfig
from trackdamage.campaign.design import plan_runs
from trackdamage.config import RunConfig
from trackdamage.defects import (
    DefectTable,
    WheelFlat,
    defect_kinds,
    defect_table,
    defect_tables,
    make_defect,
    register_defect,
    unregister_defect,
)
from trackdamage.errors import InputError
from trackdamage.solver.reference import pure_python_kernel

R = 0.625  # ye2021_bobo_locomotive wheel radius (m)
WHEELS = ("1L", "1R", "2L", "2R", "3L", "3R", "4L", "4R")


class Bump:
    """A user defect: a cosine bump of height ``height_mm`` over ``width_deg`` (no wheel radius needed)."""

    def __init__(self, height_mm, width_deg=10.0):
        self.h, self.w = height_mm * 1e-3, math.radians(width_deg)

    def radius_deviation(self, phi):
        phi = np.asarray(phi, dtype=float)
        return np.where(np.abs(phi) < self.w / 2, 0.5 * self.h * (1 + np.cos(2 * np.pi * phi / self.w)), 0.0)


@pytest.fixture
def user_kind():
    seen = {}

    def factory(depth_mm, wheel_radius):
        seen["wheel_radius"] = wheel_radius
        return Bump(-depth_mm)

    register_defect("test_dent", factory)
    register_defect("test_bump", Bump)
    yield seen
    unregister_defect("test_dent")
    unregister_defect("test_bump")


# --- registry ----------------------------------------------------------------------------------------------------


def test_builtins_are_registered_and_public():
    assert {"flat", "polygon"} <= set(defect_kinds())
    assert trackdamage.register_defect is register_defect
    assert trackdamage.defect_kinds() == defect_kinds()
    d = trackdamage.make_defect("polygon", order=3, amplitude_mm=0.2, phase_deg=90.0)
    phi = np.array([0.0, 0.3])
    assert np.allclose(d.radius_deviation(phi), 0.2e-3 * np.cos(3 * phi + math.pi / 2), rtol=0, atol=1e-18)


def test_wheel_radius_is_passed_only_to_factories_that_name_it(user_kind):
    make_defect("test_dent", wheel_radius=0.5, depth_mm=0.1)
    assert user_kind["wheel_radius"] == 0.5
    bump = make_defect("test_bump", wheel_radius=0.5, height_mm=0.1)  # Bump has no wheel_radius: not passed
    assert bump.h == pytest.approx(1e-4)
    with pytest.raises(InputError, match="needs the wheel radius"):
        make_defect("test_dent", depth_mm=0.1)


@pytest.mark.parametrize(
    ("kind", "params", "words"),
    [
        ("nope", {}, ["'nope'", "flat", "polygon"]),
        ("polygon", {"order": 3}, ["amplitude_mm", "order, amplitude_mm, phase_deg"]),
        ("polygon", {"order": 3, "amplitude_mm": 0.1, "size": 2}, ["'size'", "order, amplitude_mm, phase_deg"]),
        ("polygon", {"order": 0, "amplitude_mm": 0.1}, ["order", "0"]),
        ("polygon", {"order": 3, "amplitude_mm": -0.1}, ["amplitude_mm", "-0.1"]),
        ("polygon", {"order": 3, "amplitude_mm": float("nan")}, ["amplitude_mm", "nan"]),
        ("flat", {"length_mm": 40, "shape": "square"}, ["square", "haversine, chord"]),
        ("flat", {"length_mm": 1500}, ["length_mm", "1500", "quarter"]),
    ],
)
def test_bad_kind_or_parameters_are_one_line_input_errors(kind, params, words):
    with pytest.raises(InputError) as info:
        make_defect(kind, wheel_radius=R, **params)
    msg = str(info.value)
    assert "\n" not in msg
    for w in words:
        assert w in msg


def test_registering_checks_name_factory_and_clashes():
    with pytest.raises(InputError, match="callable"):
        register_defect("test_x", 3.0)
    with pytest.raises(InputError, match="defect name"):
        register_defect("two words", Bump)
    with pytest.raises(InputError, match="already registered"):
        register_defect("flat", Bump)
    with pytest.raises(InputError, match="radius_deviation"):
        register_defect("test_none", lambda: object())
        try:
            make_defect("test_none")
        finally:
            unregister_defect("test_none")
    assert "test_none" not in defect_kinds()


# --- DefectTable -------------------------------------------------------------------------------------------------


def test_table_checks_its_fields():
    with pytest.raises(InputError, match="equal end values"):
        DefectTable(x0=-0.01, ds=0.01, period=1.0, drop=np.array([0.0, 1e-4, 2e-5]))
    with pytest.raises(InputError, match="outside one period"):
        DefectTable(x0=-0.6, ds=0.1, period=1.0, drop=np.zeros(3))
    with pytest.raises(InputError, match="ds and period"):
        DefectTable(x0=0.0, ds=0.0, period=1.0, drop=np.zeros(3))
    t = DefectTable(x0=-0.01, ds=0.01, period=1.0, drop=[0.0, 1e-4, 0.0])
    assert t.drop.dtype == np.float64 and t.drop.flags.c_contiguous and not t.drop.flags.writeable


def test_drop_at_is_the_kernels_periodic_interpolation():
    tab = defect_table([make_defect("polygon", order=5, amplitude_mm=0.3)], R, points=257)
    pk = pure_python_kernel("kernel_common")
    x = np.random.default_rng(1).uniform(-12.0, 12.0, 400)
    ref = [pk.interp_periodic(tab.drop, tab.x0, tab.ds, tab.n, tab.period, xi)[0] for xi in x]
    assert np.array_equal(tab.drop_at(x), np.array(ref))


# --- RunConfig ---------------------------------------------------------------------------------------------------

#: RunConfig().run_id("engine-2.2.0") and one flat run's id, computed on the code before RunConfig had ``defects``
ID_DEFAULT = "1853f127a7d97c07"
ID_FLAT_2L = "f00457ad31a3cce0"


def test_run_ids_without_defects_are_unchanged():
    assert RunConfig().run_id("engine-2.2.0") == ID_DEFAULT
    assert RunConfig(speed_kmh=60, flat_length_mm=40, wheel="2L").run_id("engine-2.2.0") == ID_FLAT_2L
    assert RunConfig(defects=[]).run_id("engine-2.2.0") == ID_DEFAULT
    assert "defects" not in RunConfig().model_dump()


def test_defects_are_validated_hashable_and_change_the_run_id():
    spec = {"kind": "polygon", "wheel": "2l", "order": 20, "amplitude_mm": 0.05}
    a = RunConfig(defects=[spec])
    assert a.defects[0].wheel == "2L" and a.defects[0].params == {"order": 20, "amplitude_mm": 0.05}
    assert hash(a) == hash(RunConfig(defects=[dict(spec)])) and a == RunConfig(defects=[dict(spec)])
    assert a.run_id("e") != RunConfig().run_id("e")
    assert a.run_id("e") != RunConfig(defects=[{**spec, "amplitude_mm": 0.06}]).run_id("e")
    assert RunConfig.from_dict(a.model_dump()) == a
    for bad, word in [({**spec, "kind": "nope"}, "nope"), ({**spec, "wheel": "0R"}, "0R"),
                      ({**spec, "order": -2}, "order"), ({"kind": "flat", "wheel": "1R", "length_mm": 2000}, "2000"),
                      ({"wheel": "1R"}, "kind"), ({"kind": "flat", "wheel": "1R", "length_mm": 9, "wheel_radius": 1},
                                                  "wheel_radius")]:
        with pytest.raises(InputError, match=word):
            RunConfig(defects=[bad])


def test_any_wheelset_number_is_a_wheel_name():
    assert RunConfig(wheel="12r").wheel == "12R"
    for bad in ("0R", "1X", "R1", "01L"):
        with pytest.raises(InputError, match="wheel"):
            RunConfig(wheel=bad)


def test_updated_and_value_of_defect_keys():
    a = RunConfig(defects=[{"kind": "polygon", "wheel": "2L", "order": 20, "amplitude_mm": 0.05}])
    b = a.updated(**{"defects.0.amplitude_mm": 0.08, "speed_kmh": 50})
    assert b.defects[0].params["amplitude_mm"] == 0.08 and b.speed_kmh == 50 and b.defects[0].params["order"] == 20
    assert b.value_of("defects.0.amplitude_mm") == 0.08
    assert b.value_of("defects.0.phase_deg") == 0.0  # the factory's default
    assert b.value_of("defects.3.order") is None
    with pytest.raises(InputError, match="no defect 1"):
        a.updated(**{"defects.1.order": 3})
    with pytest.raises(InputError, match="amplitude_mm"):
        a.updated(**{"defects.0.amplitude_mm": -1.0})


def test_toml_defects(tmp_path):
    p = tmp_path / "run.toml"
    p.write_text('speed_kmh = 60\n[[defects]]\nkind = "polygon"\nwheel = "2L"\norder = 20\namplitude_mm = 0.05\n')
    assert RunConfig.from_toml(p).defects[0].params == {"order": 20, "amplitude_mm": 0.05}
    p.write_text('[run]\nspeed_kmh = 60\n[[run.defects]]\nkind = "flat"\nwheel = "3R"\nlength_mm = 20\n')
    c = RunConfig.from_toml(p)
    assert c.speed_kmh == 60 and c.defects[0].kind == "flat" and c.defects[0].wheel == "3R"
    p.write_text('[run]\nspeed_kmh = 60\n[[defects]]\nkind = "flat"\nwheel = "3R"\nlength_mm = 20\n')
    assert RunConfig.from_toml(p).defects[0].wheel == "3R"
    p.write_text('[run]\n[[run.defects]]\nkind = "flat"\nwheel = "3R"\nlength_mm = 20\n'
                 '[[defects]]\nkind = "flat"\nwheel = "1R"\nlength_mm = 20\n')
    with pytest.raises(InputError, match="not both"):
        RunConfig.from_toml(p)


# --- defect_tables -----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("shape", ["haversine", "chord"])
def test_a_lone_builtin_flat_is_the_wheelflat_table_bit_for_bit(shape):
    wf = WheelFlat(0.04, R, shape)
    for cfg, wheel in [(RunConfig(flat_length_mm=40, flat_shape=shape, wheel="2R"), "2R"),
                       (RunConfig(defects=[{"kind": "flat", "wheel": "3L", "length_mm": 40, "shape": shape}]), "3L")]:
        tables = defect_tables(cfg, WHEELS, R)
        assert list(tables) == [wheel]
        t = tables[wheel]
        assert t.x0 == wf.table_rolled[0] and t.ds == wf.table_rolled[1] - wf.table_rolled[0]
        assert t.period == wf.circumference and np.array_equal(t.drop, wf.table_drop)


def test_wheels_without_defects_have_no_table_and_unknown_wheels_are_named():
    assert defect_tables(RunConfig(), WHEELS, R) == {}
    for cfg, word in [(RunConfig(wheel="5R"), "'5R'"),
                      (RunConfig(defects=[{"kind": "flat", "wheel": "9L", "length_mm": 10}]), "'9L'")]:
        with pytest.raises(InputError) as info:
            defect_tables(cfg, WHEELS, R)
        assert word in str(info.value) and "1L, 1R, 2L" in str(info.value)


def test_shorthand_and_list_on_one_wheel_sum_their_deviations(user_kind):
    cfg = RunConfig(flat_length_mm=30, wheel="1R",
                    defects=[{"kind": "test_bump", "wheel": "1R", "height_mm": 0.0},
                             {"kind": "polygon", "wheel": "4L", "order": 7, "amplitude_mm": 0.1}])
    tables = defect_tables(cfg, WHEELS, {w: R for w in WHEELS})
    assert set(tables) == {"1R", "4L"}
    alone = WheelFlat(0.03, R)
    # a zero bump on top: the generic envelope of the flat alone, within the WheelFlat comparison tolerance
    # (tests/regression/test_defect_envelope.py)
    assert np.max(np.abs(tables["1R"].drop_at(alone.table_rolled) - alone.table_drop)) < 1e-6 * alone.depth
    assert tables["4L"].x0 == -math.pi * R and tables["4L"].drop[0] == tables["4L"].drop[-1]


# --- campaigns ---------------------------------------------------------------------------------------------------

CAMPAIGN = """
[base]
distance_m = 25.0
[[base.defects]]
kind = "polygon"
wheel = "2L"
order = 20
amplitude_mm = 0.05
[vary]
speed_kmh = {min = 30, max = 90}
"defects.0.amplitude_mm" = {min = 0.0, max = 0.1}
[design]
kind = "lhs"
n = 5
[baseline]
speed_kmh = 30
"defects.0.amplitude_mm" = 0.0
"""


def test_campaign_varies_a_defect_parameter(tmp_path):
    p = tmp_path / "c.toml"
    p.write_text(CAMPAIGN)
    cfg = CampaignConfig.from_toml(p)
    assert cfg.is_numeric("defects.0.amplitude_mm")
    assert cfg.surrogate_inputs() == ("speed_kmh", "defects.0.amplitude_mm")
    plan = plan_runs(cfg, "e")
    design = [r for r in plan if r.role == "design"]
    assert len(design) == 5
    amps = [r.config.defects[0].params["amplitude_mm"] for r in design]
    assert amps == [r.point["defects.0.amplitude_mm"] for r in design]
    assert all(0.0 <= a <= 0.1 for a in amps) and len(set(amps)) == 5
    assert all(r.config.defects[0].params["order"] == 20 for r in design)
    bl = [r for r in plan if r.role == "baseline"][0]
    assert bl.point == {"speed_kmh": 30.0, "defects.0.amplitude_mm": 0.0}
    # TOML's unquoted dotted key (nested tables) means the same
    p.write_text(CAMPAIGN.replace('"defects.0.amplitude_mm"', "defects.0.amplitude_mm"))
    assert CampaignConfig.from_toml(p).vary == cfg.vary


@pytest.mark.parametrize(
    ("edit", "word"),
    [
        (lambda s: s.replace('"defects.0.amplitude_mm" = 0.0\n', ""), "[baseline]"),
        (lambda s: s.replace('"defects.0.amplitude_mm" = 0.0\n', "defects = []\n"), "no number"),
        (lambda s: s.replace('"defects.0.amplitude_mm" = {', '"defects.1.amplitude_mm" = {'), "no defect 1"),
        (lambda s: s.replace('"defects.0.amplitude_mm" = {min = 0.0, max = 0.1}', '"defects.0.wheel" = ["1R", "2L"]'),
         "numeric"),
        (lambda s: s.replace("max = 0.1", "max = -0.1"), "max"),
        (lambda s: s.replace("max = 0.1}", "max = 0.1}\n\"defects.0.size\" = [1, 2]"), "size"),
    ],
)
def test_campaign_defect_keys_are_checked(tmp_path, edit, word):
    p = tmp_path / "c.toml"
    p.write_text(edit(CAMPAIGN))
    with pytest.raises(InputError, match=word.replace("[", r"\[").replace("]", r"\]")):
        CampaignConfig.from_toml(p)


def test_the_docs_worked_example_runs(tmp_path, capsys):
    import re
    import tomllib
    from pathlib import Path

    page = (Path(__file__).parents[2] / "docs" / "architecture.md").read_text(encoding="utf-8")
    text = page.split("## How to add a wheel defect")[1].split("\n## ")[0]  # the defect section
    python = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    tomls = re.findall(r"```toml\n(.*?)```", text, flags=re.S)
    assert len(python) == 1 and len(tomls) == 2
    try:
        exec(compile(python[0], "defect.md", "exec"), {})
        out = capsys.readouterr().out
        assert "0.972 d" in out and "has no parameter 'length'" in out
        p = tmp_path / "run.toml"
        p.write_text(tomls[0])
        assert RunConfig.from_toml(p).defects[0].kind == "my_flat"
    finally:
        unregister_defect("my_flat")
    cfg = CampaignConfig.from_dict(tomllib.loads(tomls[1]))
    assert cfg.surrogate_inputs() == ("speed_kmh", "defects.0.amplitude_mm")


def _polygon_stand_in(config):
    """A cheap stand-in simulator: smooth outputs of speed and the polygon amplitude (not physics)."""
    a = config["defects"][0]["amplitude_mm"] if config.get("defects") else 0.0
    v = config["speed_kmh"]
    return {"Q_kN": 100.0 + 0.5 * v + 800.0 * a * v / 60, "T_s": 1.0 + a, "T_cf": 1e16 * (1 + 3 * a + v / 90),
            "Tgamma_J_per_m": 5.0 + 40 * a + v / 30, "R_cf_1e-5_per_axle": 1.0 + a * v / 50, "wheel": "1R"}


def test_campaign_table_and_surrogates_take_the_defect_input(tmp_path):
    from trackdamage.campaign import run_campaign
    from trackdamage.campaign.report import fit_surrogates

    data = {"base": {"distance_m": 25.0, "defects": [{"kind": "polygon", "wheel": "2L", "order": 20,
                                                       "amplitude_mm": 0.05}]},
            "vary": {"speed_kmh": [30, 60, 90], "defects.0.amplitude_mm": [0.0, 0.05, 0.1]},
            "baseline": {"speed_kmh": 30, "defects.0.amplitude_mm": 0.0},
            "surrogate": {"modes": ["dace"], "figures": False}}
    res = run_campaign(CampaignConfig.from_dict(data), tmp_path, executor="serial", run_fn=_polygon_stand_in,
                       engine_version="test-defects", report=False)
    t = res.table
    assert res.n_done == 9 and len(t) == 9  # the baseline (30 km/h, 0 mm) is a grid point
    assert sorted(set(t["defects.0.amplitude_mm"])) == [0.0, 0.05, 0.1]
    assert t["defects.0.amplitude_mm"].dtype.kind == "f"
    row = t[(t["speed_kmh"] == 90) & (t["defects.0.amplitude_mm"] == 0.1)].iloc[0]
    assert row["Q_kN"] == pytest.approx(_polygon_stand_in({"speed_kmh": 90, "defects": [{"amplitude_mm": 0.1}]})["Q_kN"])
    assert json.loads(row["defects"])[0]["amplitude_mm"] == 0.1
    models = fit_surrogates(t, ("speed_kmh", "defects.0.amplitude_mm"), ("q_TS",), mode="dace")
    assert not isinstance(models["q_TS"], str)
    assert (tmp_path / "table.csv").read_text().splitlines()[0].count("defects.0.amplitude_mm") == 1
