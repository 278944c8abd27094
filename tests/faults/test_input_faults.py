"""Fault injection, bad input (issue 10, parts 3-5): every command refuses malformed files and absurd values with
exit code 2 and exactly one ``error:`` line on stderr, no traceback; the preflight refuses impossible work at once,
without allocating it; the API raises :class:`trackdamage.InputError` listing every bad field.

References: the refusals are checked against the inputs' own arithmetic (steps = distance / (V dt)), the memory
estimate against the arrays a real run allocates (``nbytes``), the geometry limits against the S1002 profile's
sections (EN 13715) and the run-count limit against the product of the grid's level counts.
"""

from __future__ import annotations

import json
import math
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import trackdamage as td
from trackdamage import InputError
from trackdamage.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

# --- the bad files ---------------------------------------------------------------------------------------------
BINARY = bytes(range(256)) * 8  # NUL bytes and every invalid UTF-8 lead byte
LATIN1 = "# r\xe9sum\xe9 caf\xe9\n".encode("latin-1")  # text, but not UTF-8


def run_cli(monkeypatch, capsys, *args) -> tuple[int, str, str]:
    """The CLI in-process, as the console script runs it; (exit code, stdout, stderr)."""
    monkeypatch.setattr(sys, "argv", ["trackdamage", *map(str, args)])
    with pytest.raises(SystemExit) as exc:
        main()
    out, err = capsys.readouterr()
    return exc.value.code, out, err


def assert_refused(result, *fragments) -> str:
    code, out, err = result
    assert "Traceback" not in err and "Traceback" not in out
    lines = err.strip().splitlines()
    assert code == 2, (code, err)
    assert len(lines) == 1, err
    assert lines[0].startswith("error: "), lines[0]
    for f in fragments:
        assert f in lines[0], lines[0]
    return lines[0]


def write(path: Path, content: bytes | str) -> Path:
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    return path


TOML_FAULTS = {
    "empty": b"",
    "binary": BINARY,
    "not-utf8": LATIN1 + b"speed_kmh = 30\n",
    "truncated": b"speed_kmh = 30\ndistance_m = ",
    "wrong-type": b'speed_kmh = "fast"\n',
    "nan": b"speed_kmh = nan\n",
    "inf": b"distance_m = inf\n",
}


# --- simulate --------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind", sorted(TOML_FAULTS))
def test_simulate_config_toml(kind, tmp_path, monkeypatch, capsys):
    f = write(tmp_path / "run.toml", TOML_FAULTS[kind])
    assert_refused(run_cli(monkeypatch, capsys, "simulate", "--config", f))


@pytest.mark.parametrize("kind", ["empty", "binary", "not-utf8", "truncated"])
def test_simulate_vehicle_parameter_set(kind, tmp_path, monkeypatch, capsys):
    vehicle = write(tmp_path / "vehicle.toml", TOML_FAULTS[kind])
    run = write(tmp_path / "run.toml", f'vehicle = "{vehicle}"\n')
    assert_refused(run_cli(monkeypatch, capsys, "simulate", "--config", run), "vehicle.toml")


CSV_IRREGULARITY = {
    "empty": b"",
    "binary": BINARY,
    "not-utf8": LATIN1 + b"0,0,0\n200,0,0\n",
    "truncated": b"distance,left,right\n0,0,0\n200,0",
    "wrong-type": b"distance,left,right\n0,a,b\n200,c,d\n",
    "nan": b"distance,left,right\n0,nan,0\n200,0,0\n",
    "inf": b"distance,left,right\n0,0,inf\n200,0,0\n",
}


@pytest.mark.parametrize("kind", sorted(CSV_IRREGULARITY))
def test_simulate_irregularity_csv(kind, tmp_path, monkeypatch, capsys):
    f = write(tmp_path / "irr.csv", CSV_IRREGULARITY[kind])
    assert_refused(run_cli(monkeypatch, capsys, "simulate", "--model", "vertical", "--distance", "10",
                           "--irregularity", f), "irr.csv")


@pytest.mark.parametrize("args, fragments", [
    (["--distance", "1e12"], ["2.4e+15 steps", "2e+08 steps", "--max-steps"]),
    (["--dt-ms", "1e-9"], ["1.2e+13 steps", "--max-steps"]),
    (["--speed", "1e-6"], ["7.2e+12 steps", "--max-steps"]),
    (["--distance", "1000", "--max-steps", "1e5"], ["2.4e+06 steps", "the limit is 1e+05 steps"]),
    (["--distance", "2e4", "--max-memory-gb", "1"], ["GB of histories", "the limit is 1 GB"]),
    (["--speed", "1200"], ["1000"]),
    (["--speed", "nan"], ["--speed"]),
    (["--distance", "inf"], ["--distance"]),
    (["--flat-length", "1e9"], ["quarter of the wheel circumference"]),
])
def test_simulate_impossible_work_refused_at_once(args, fragments, monkeypatch, capsys):
    run_cli(monkeypatch, capsys, "simulate", "--distance", "1e12")  # warm the imports
    t0 = time.perf_counter()
    tracemalloc.start()
    try:
        result = run_cli(monkeypatch, capsys, "simulate", *args)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert time.perf_counter() - t0 < 2.0
    assert peak < 50e6  # nothing proportional to the run (1e12 m would be petabytes)
    assert_refused(result, *fragments)


@pytest.mark.parametrize("opt, name", [("--plot", "fig.xyz"), ("--plot", "fig"), ("--out", "run.txt"),
                                       ("--out", "sub")])
def test_simulate_output_paths_checked_before_the_run(opt, name, tmp_path, monkeypatch, capsys):
    (tmp_path / "sub").mkdir()
    from trackdamage import simulation

    def never(*a, **k):
        raise AssertionError("the run started before the output path was checked")

    monkeypatch.setattr(simulation.Simulation, "run", never)
    assert_refused(run_cli(monkeypatch, capsys, "simulate", opt, tmp_path / name), opt)


def test_output_path_under_a_file_refused(tmp_path):
    from trackdamage.preflight import PLOT_FORMATS, check_output_path

    f = write(tmp_path / "file", b"x")
    with pytest.raises(InputError, match="not a directory"):
        check_output_path(f / "fig.png", PLOT_FORMATS, "--plot")
    assert check_output_path(tmp_path / "new" / "fig.PDF", PLOT_FORMATS, "--plot") == tmp_path / "new" / "fig.PDF"


# --- contact ---------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("args, fragments", [
    (["--gauge-mm", "1361", "--flange-back-mm", "1360"], ["on the flange", "gauge of"]),
    (["--gauge-mm", "1560"], ["off the tread"]),
    (["--wheel-radius-mm", "1"], ["165-650 mm"]),
    (["--wheel-radius-mm", "5000"], ["165-650 mm"]),
    (["--load-kN", "1e12"], ["0-500 kN"]),
    (["--load-kN", "nan"], ["--load-kN"]),
    (["--gauge-mm", "inf"], ["--gauge-mm"]),
    (["--flange-back-mm", "-1"], ["--flange-back-mm"]),
    (["--inclination", "1:0"], ["inclination"]),
    (["--plot", "x.xyz"], ["--plot", ".png"]),
])
def test_contact_geometry_that_means_nothing(args, fragments, monkeypatch, capsys):
    assert_refused(run_cli(monkeypatch, capsys, "contact", *args), *fragments)


def test_running_contact_range_from_the_profile():
    """The allowed gauge - flange back range is where the centred contact lies on S1002's tread (EN 13715 section
    B, -26.0 .. +32.16 mm from the tape circle); its ends are refused just outside, accepted just inside, and the
    standard 1435 / 1360 mm wheelset lies well inside."""
    from trackdamage.contact.geometry import contact_point, track_pair
    from trackdamage.contact.nominal import TREAD_ZONES, allowed_gauge_clearance, nominal_contact

    lo_d, hi_d = allowed_gauge_clearance("S1002", "60E2", 1 / 40, 1.360, 0.625)
    assert lo_d < 0.075 < hi_d
    lo, hi = TREAD_ZONES["S1002"]
    y_in = contact_point(track_pair("S1002", "60E2", 1 / 40, 1.360 + lo_d, 1.360, 0.625), 0.0).y_wheel
    y_out = contact_point(track_pair("S1002", "60E2", 1 / 40, 1.360 + lo_d - 0.0005, 1.360, 0.625), 0.0).y_wheel
    assert lo <= y_in <= hi and not lo <= y_out <= hi
    nominal_contact(gauge=1.360 + lo_d)
    with pytest.raises(InputError, match="on the flange"):
        nominal_contact(gauge=1.360 + lo_d - 0.0005)


def test_hertz_ellipse_wider_than_the_rail_head_refused(monkeypatch):
    """With the load limit lifted, the issue's 1e12 N load is still refused by its Hertz ellipse (a, b ~ N^(1/3):
    metres) against the 73 mm head of 60E2; 490 kN, within the range, gives an ellipse of a few cm and passes."""
    from trackdamage.contact import nominal

    ok = nominal.nominal_contact(load=4.9e5)
    assert 2 * max(ok.a, ok.b) < 2 * nominal.rail_head_limits("60E2")
    monkeypatch.setattr(nominal, "MAX_WHEEL_LOAD", 1e30)
    with pytest.raises(InputError, match="wider than the 73 mm head"):
        nominal.nominal_contact(load=1e15)


# --- fit and predict -------------------------------------------------------------------------------------------
CSV_FIT = {
    "empty": b"",
    "binary": BINARY,
    "not-utf8": LATIN1 + b"x,y\n1,2\n2,3\n3,5\n",
    "truncated": b"x,y\n1,2\n2,3\n3,",
    "wrong-type": b"x,y\n1,2\n2,three\n3,5\n",
    "nan": b"x,y\n1,2\n2,nan\n3,5\n",
    "inf": b"x,y\n1,2\n2,inf\n3,5\n",
    "header-only": b"x,y\n",
}


@pytest.mark.parametrize("kind", sorted(CSV_FIT))
def test_fit_csv(kind, tmp_path, monkeypatch, capsys):
    f = write(tmp_path / "data.csv", CSV_FIT[kind])
    assert_refused(run_cli(monkeypatch, capsys, "fit", f, "--x", "x", "--y", "y", "--out", tmp_path / "m.json"),
                   "data.csv")


@pytest.fixture(scope="module")
def model_dict():
    table = td.quantification_indices(td.load_table_b1())
    return td.Kriging(mode="dace").fit(table[["speed_kmh", "flat_length_mm"]], table["q_AW"]).to_dict()


def _forged(d: dict, **changes) -> str:
    d = json.loads(json.dumps(d))
    d.update(changes)
    return json.dumps(d)


@pytest.mark.parametrize("kind", ["empty", "binary", "not-utf8", "truncated", "names-int", "x-1e308", "y-1e308",
                                  "x-string", "theta-nan", "y-inf", "params-list", "list", "noise-string"])
def test_predict_model_json(kind, model_dict, tmp_path, monkeypatch, capsys):
    good = json.dumps(model_dict)
    X = model_dict["X_train"]
    content = {
        "empty": "",
        "binary": BINARY,
        "not-utf8": LATIN1 + good.encode(),
        "truncated": good[: len(good) // 2],
        "names-int": _forged(model_dict, feature_names_in=5),
        "x-1e308": _forged(model_dict, X_train=[[1e308, -1e308]] + X[1:]),
        "y-1e308": _forged(model_dict, y_train=[1e308] + model_dict["y_train"][1:]),
        "x-string": _forged(model_dict, X_train="abc"),
        "theta-nan": good.replace(json.dumps(model_dict["theta"]), "[NaN, 1.0]"),
        "y-inf": _forged(model_dict, y_train=[float("inf")] + model_dict["y_train"][1:]),
        "params-list": _forged(model_dict, params=[1, 2]),
        "list": "[1, 2, 3]",
        "noise-string": _forged(model_dict, noise_level="big"),
    }[kind]
    f = write(tmp_path / "model.json", content)
    line = assert_refused(run_cli(monkeypatch, capsys, "predict", f, "--flat-length", "20", "--speed", "60"))
    if kind not in ("empty", "binary", "not-utf8", "truncated", "list"):
        assert "malformed Kriging model" in line


def test_predict_good_model_still_loads(model_dict, tmp_path, monkeypatch, capsys):
    f = write(tmp_path / "model.json", json.dumps(model_dict))
    code, out, err = run_cli(monkeypatch, capsys, "predict", f, "--flat-length", "20", "--speed", "60", "--json")
    assert code == 0 and math.isfinite(json.loads(out)["value"]), err


# --- paper -----------------------------------------------------------------------------------------------------
def test_paper_out_under_a_file(tmp_path, monkeypatch, capsys):
    f = write(tmp_path / "file", b"x")
    assert_refused(run_cli(monkeypatch, capsys, "paper", "--out", f / "out"))


# --- campaign --------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind", sorted(TOML_FAULTS))
def test_campaign_run_toml(kind, tmp_path, monkeypatch, capsys):
    f = write(tmp_path / "c.toml", TOML_FAULTS[kind])
    assert_refused(run_cli(monkeypatch, capsys, "campaign", "run", f, "--out", tmp_path / "c"))
    assert not (tmp_path / "c").exists()


def _grid_toml(tmp_path: Path, step_mm: str, name: str = "grid.toml") -> Path:
    text = (EXAMPLES / "paper-grid.toml").read_text().replace("step = 5 }", f"step = {step_mm} }}")
    return write(tmp_path / name, text)


def test_campaign_2p8e9_run_grid_refused_before_any_list(tmp_path, monkeypatch, capsys):
    """7 speeds x (40 mm / 1e-7 mm + 1) flat lengths = 2.8e9 runs: refused by counting, within a second or two,
    without building a list (a list of 2.8e9 points would need hundreds of GB)."""
    f = _grid_toml(tmp_path, "1e-7")
    cfg = td.CampaignConfig.from_toml(f)
    expected = 7 * (round(40 / 1e-7) + 1)
    from trackdamage.preflight import campaign_run_count

    assert campaign_run_count(cfg) >= expected
    run_cli(monkeypatch, capsys, "campaign", "run", _grid_toml(tmp_path, "5", "warm.toml"), "--out", tmp_path / "x",
            "--max-runs", "1")  # warm the imports (refused: 64 runs > 1)
    t0 = time.perf_counter()
    tracemalloc.start()
    try:
        result = run_cli(monkeypatch, capsys, "campaign", "run", f, "--out", tmp_path / "c")
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert time.perf_counter() - t0 < 2.0 and peak < 50e6
    assert_refused(result, "2.8e+09 runs", "1e+05 runs", "--max-runs")
    with pytest.raises(InputError, match="2.8e\\+09 runs"):
        td.campaign.design_points(cfg)  # the library refuses too, before itertools.product


def test_campaign_max_runs_and_max_steps(tmp_path, monkeypatch, capsys):
    f = _grid_toml(tmp_path, "5")  # 7 x 9 = 63 points and the baseline among them
    assert_refused(run_cli(monkeypatch, capsys, "campaign", "run", f, "--out", tmp_path / "a", "--max-runs", "50"),
                   "runs; the limit is 50 runs")
    long = _grid_toml(tmp_path, "5").read_text().replace("distance_m = 100.0", "distance_m = 1e12")
    assert_refused(run_cli(monkeypatch, capsys, "campaign", "run", write(tmp_path / "long.toml", long),
                           "--out", tmp_path / "b"), "steps; the limit is 2e+08 steps", "--max-steps")
    # --max-steps lifts the step limit; the memory of the longest run (1e12 m: 1e14 steps) still refuses it
    assert_refused(run_cli(monkeypatch, capsys, "campaign", "run", tmp_path / "long.toml", "--out", tmp_path / "b",
                           "--max-steps", "1e20"), "GB of histories", "workers")
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()
    assert "TRACKDAMAGE_MAX_STEPS" not in __import__("os").environ  # the option does not leak past the command


def test_campaign_hour_warning(monkeypatch):
    """63 runs of 5 km at 30-90 km/h: sum of distance / V over the points, at the full model's 2x real time on one
    worker, is hours: one warning line. The 100 m paper grid on 2 workers is minutes: no warning."""
    from trackdamage.campaign.estimate import campaign_warning, check_campaign
    from trackdamage.preflight import ENV_MAX_MEMORY_GB, REAL_TIME_FACTOR

    monkeypatch.setenv(ENV_MAX_MEMORY_GB, "1e6")  # a 5 km run stores 22 GB: allowed here, only the time matters

    text = (EXAMPLES / "paper-grid.toml").read_text()
    cfg = td.CampaignConfig.from_dict(__import__("tomllib").loads(text.replace("distance_m = 100.0",
                                                                               "distance_m = 5000.0")))
    est = check_campaign(cfg, workers=1)
    speeds = np.arange(30, 91, 10) / 3.6
    sim = 9 * np.sum(5000.0 / speeds) + 5000.0 / (30 / 3.6)  # 9 flat lengths per speed, plus the baseline
    assert est.sim_s == pytest.approx(sim)
    assert est.wall_s == pytest.approx(sim / REAL_TIME_FACTOR["full"])
    w = campaign_warning(est)
    assert w.startswith("warning: ") and "\n" not in w and "h on 1 worker" in w
    small = td.CampaignConfig.from_dict(__import__("tomllib").loads(text))
    assert campaign_warning(check_campaign(small, workers=2)) is None


@pytest.mark.parametrize("what", ["missing", "file", "empty-dir"])
def test_campaign_status_and_report_on_no_campaign(what, tmp_path, monkeypatch, capsys):
    d = tmp_path / "camp"
    if what == "file":
        write(d, BINARY)
    elif what == "empty-dir":
        d.mkdir()
    for cmd in ("status", "report"):
        assert_refused(run_cli(monkeypatch, capsys, "campaign", cmd, d))


# --- modes, irregularity ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind", ["empty", "binary", "not-utf8", "wrong-type"])
def test_modes_config_toml(kind, tmp_path, monkeypatch, capsys):
    f = write(tmp_path / "run.toml", TOML_FAULTS[kind])
    assert_refused(run_cli(monkeypatch, capsys, "modes", "--speed", "90", "--config", f))


@pytest.mark.parametrize("args", [["modes", "--speed", "nan"], ["modes", "--speed", "inf"],
                                  ["irregularity", "--level", "low", "--length-m", "nan"],
                                  ["irregularity", "--level", "low", "--length-m", "1e15"],
                                  ["irregularity", "--level", "low", "--speed", "inf"],
                                  ["irregularity", "--level", "low", "--seeds", "0"]])
def test_modes_and_irregularity_values(args, monkeypatch, capsys):
    assert_refused(run_cli(monkeypatch, capsys, *args))


# --- the API ---------------------------------------------------------------------------------------------------
def test_runconfig_raises_input_error_listing_every_bad_field():
    with pytest.raises(InputError) as exc:
        td.RunConfig(speed_kmh=-1, dt_ms=0, distance_m=float("nan"), wheel="9Z", bogus=1)
    assert isinstance(exc.value, ValueError)
    msg = str(exc.value)
    assert "\n" not in msg
    for field in ("speed_kmh", "dt_ms", "distance_m", "wheel", "bogus"):
        assert f"{field}: " in msg, msg
    with pytest.raises(InputError, match="speed_kmh"):
        td.RunConfig.model_validate({"speed_kmh": -1})
    with pytest.raises(InputError, match="speed_kmh"):
        td.RunConfig().updated(speed_kmh=-1)


def test_campaign_config_raises_input_error():
    with pytest.raises(InputError, match="vary"):
        td.CampaignConfig()
    with pytest.raises(InputError, match="design: kind|design.kind"):
        td.CampaignConfig(vary={"speed_kmh": [30]}, design={"kind": "grod"})


@pytest.mark.parametrize("build", [
    lambda: td.Kriging(mode="x").fit([[0.0], [1.0], [2.0]], [0.0, 1.0, 4.0]),
    lambda: td.Kriging(correlation="nope").fit([[0.0], [1.0], [2.0]], [0.0, 1.0, 4.0]),
    lambda: td.Kriging(theta0="abc").fit([[0.0], [1.0], [2.0]], [0.0, 1.0, 4.0]),
    lambda: td.Kriging(theta_bounds=[[1, 2], [3]]).fit([[0.0], [1.0], [2.0]], [0.0, 1.0, 4.0]),
    lambda: td.Kriging(nugget="x").fit([[0.0], [1.0], [2.0]], [0.0, 1.0, 4.0]),
    lambda: td.make_irregularity("erri-low", 1e15),  # 2e16 points: refused, not a MemoryError
    lambda: td.Kriging().fit([[0.0], [1.0]], [0.0, float("nan")]),
    lambda: td.Kriging.from_dict({"schema": 5}),
    lambda: td.Simulation(td.RunConfig(distance_m=1e12)),
    lambda: td.Simulation("not a config"),
    lambda: td.nominal_contact(wheel_radius=0.001),
    lambda: td.nominal_contact(load=float("inf")),
    lambda: td.track_pair(gauge=float("nan")),
    lambda: td.WheelFlat(-1.0, 0.625),
    lambda: td.make_irregularity("nope", 100.0),
    lambda: td.modal_analysis(float("nan")),
])
def test_public_constructors_raise_input_error(build):
    with pytest.raises(InputError):
        build()


# --- the memory estimate against a real run --------------------------------------------------------------------
@pytest.mark.parametrize("model, output_every", [("vertical", 1), ("full", 4)])
def test_history_memory_estimate_matches_a_real_run(model, output_every):
    """The preflight's estimate of the stored histories against the nbytes of the arrays a 9.5 m run allocates
    (issue 10 asks for 20 %; the estimate counts the same arrays)."""
    cfg = td.RunConfig(speed_kmh=60, distance_m=9.5, model=model, output_every=output_every, irregularity="none")
    sim = td.Simulation(cfg)
    h = sim.run().histories
    actual = sum(v.nbytes for v in vars(h).values() if isinstance(v, np.ndarray))
    assert sim.estimate.steps == pytest.approx(sim.n_steps, abs=1)
    assert sim.estimate.history_bytes == pytest.approx(actual, rel=0.2)
