"""``trackdamage simulate`` end to end: JSON summary, NetCDF and plot outputs, one-line errors without traceback."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

EXE = str(Path(sys.executable).parent / "trackdamage")
SHORT = "9.3"  # settling 5 m + one wheel revolution (3.93 m) + margin


def _run(*args, timeout=120):
    return subprocess.run([EXE, "simulate", *args], capture_output=True, text=True, timeout=timeout)


def test_json_summary_netcdf_and_plot(tmp_path):
    nc, png = tmp_path / "run.nc", tmp_path / "fig.png"
    r = _run("--speed", "90", "--flat-length", "40", "--distance", SHORT, "--json", "--out", str(nc), "--plot", str(png))
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    for k in ("Q_kN", "Q_static_kN", "T_s", "T_cf", "Tgamma_J_per_m", "R_cf", "wheel", "sim_s", "wall_s",
              "Y_kN", "Y_qst_kN", "Y_over_Q"):
        assert k in s
    assert s["model"] == "full"  # engine II by default
    assert s["wheel"] == "1R" and s["speed_kmh"] == 90 and s["flat_length_mm"] == 40
    assert s["Q_kN"] > s["Q_static_kN"]
    assert nc.stat().st_size > 0 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert r.stderr == ""  # no progress bar when stderr is not a terminal


def test_config_file_and_text_output(tmp_path):
    cfg = tmp_path / "run.toml"
    cfg.write_text(f'[run]\nspeed_kmh = 30.0\nflat_length_mm = 10.0\nwheel = "2L"\ndistance_m = {SHORT}\n'
                   'irregularity = "none"\n')
    r = _run("--config", str(cfg))
    assert r.returncode == 0, r.stderr
    assert "wheel 2L, 30 km/h, flat 10 mm" in r.stdout and "Q (Eq. 15)" in r.stdout


def test_vertical_model_option():
    r = _run("--speed", "60", "--flat-length", "20", "--distance", SHORT, "--model", "vertical", "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["model"] == "vertical" and "Y_kN" not in s and s["Q_kN"] > s["Q_static_kN"]
    h = subprocess.run([EXE, "simulate", "--help"], capture_output=True, text=True, timeout=60)
    assert "--model" in h.stdout and "vertical" in h.stdout


def test_curve_options():
    r = _run("--speed", "70", "--curve-radius", "600", "--cant-mm", "60", "--transition-m", "30", "--distance", "100",
             "--irregularity", "none", "--json", timeout=300)
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["curve_radius_m"] == 600.0 and s["cant_mm"] == 60.0 and s["cant_deficiency_mm"] > 0
    assert s["Y_mean_kN_all"]["1R"] > 2.0 and s["transition"]["Y_max_kN"] > 0
    h = subprocess.run([EXE, "simulate", "--help"], capture_output=True, text=True, timeout=60)
    assert "--curve-radius" in h.stdout and "--cant-mm" in h.stdout


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--speed", "0", "--flat-length", "10"], "--speed must be > 0"),
        (["--speed", "-30", "--flat-length", "10"], "--speed must be > 0"),
        (["--speed", "30", "--flat-length", "1200"], "quarter of the wheel circumference"),
        (["--speed", "30", "--flat-length", "10", "--wheel", "5R"], "unknown wheel '5R'"),
        (["--speed", "30", "--flat-length", "10", "--dt-ms", "1"], "too large to resolve the wheel-rail contact"),
        (["--speed", "30", "--flat-length", "10", "--irregularity", "bogus.csv"], "bogus.csv"),
        (["--speed", "30", "--flat-length", "10", "--model", "lateral"], "--model must be"),
        (["--speed", "30", "--cant-mm", "50"], "set curve_radius_m > 0"),
        (["--speed", "30", "--curve-radius", "40"], "at least 100 m"),
        (["--speed", "30", "--curve-radius", "600", "--curve-direction", "up"], "curve_direction"),
        (["--speed", "30", "--curve-radius", "600", "--distance", "30"], "ends before the steady curve"),
    ],
)
def test_bad_input_one_line_error(args, needle):
    r = _run(*args)
    assert r.returncode != 0
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and needle in lines[0], r.stderr
    assert "Traceback" not in r.stderr


def test_malformed_config_and_irregularity_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[run\nspeed_kmh = ")
    r = _run("--config", str(bad))
    assert r.returncode != 0 and r.stderr.startswith("error: ") and "malformed TOML" in r.stderr
    csv = tmp_path / "irr.csv"
    csv.write_text("distance,left,right\n0,0.001,oops\n")
    r = _run("--speed", "30", "--flat-length", "10", "--irregularity", str(csv))
    assert r.returncode != 0 and r.stderr.startswith("error: ") and "Traceback" not in r.stderr


def test_progress_bar_only_on_a_terminal(monkeypatch, capsys):
    from trackdamage.cli import cmd_simulate

    monkeypatch.setattr("sys.stderr.isatty", lambda: False, raising=False)
    assert cmd_simulate._progress_bar() is None
    monkeypatch.setattr("sys.stderr.isatty", lambda: True, raising=False)
    cb = cmd_simulate._progress_bar()
    cb(50, 100)
    cb(100, 100)
    err = capsys.readouterr().err
    assert " 50 %" in err and "100 %" in err and err.endswith("\n")


def test_progress_callback_reaches_total():
    from trackdamage.config import RunConfig
    from trackdamage.simulation import Simulation

    calls = []
    sim = Simulation(RunConfig(speed_kmh=90, flat_length_mm=0, distance_m=float(SHORT), irregularity="none"))
    sim.run(progress=lambda done, total: calls.append((done, total)))
    assert calls and calls[-1] == (sim.n_steps, sim.n_steps)
    assert all(b[0] > a[0] for a, b in zip(calls, calls[1:]))


def test_defect_option(tmp_path):
    """--defect, repeatable: a polygon on --wheel and a positioned flat on another wheel; the summary's wheel is
    loaded by its polygon, and the text output lists both defects."""
    base = ["--model", "vertical", "--speed", "60", "--distance", SHORT, "--irregularity", "none", "--wheel", "2L"]
    r = _run(*base, "--json")
    assert r.returncode == 0, r.stderr
    healthy = json.loads(r.stdout)
    r = _run(*base, "--json", "--defect", "polygon:order=20,amplitude_mm=0.05,phase_deg=90")
    assert r.returncode == 0, r.stderr
    poly = json.loads(r.stdout)
    assert poly["wheel"] == "2L" and poly["Q_kN"] > healthy["Q_kN"] + 1.0
    r = _run(*base, "--defect", "polygon:order=20,amplitude_mm=0.05", "--defect",
             "flat:length_mm=30,position_deg=120,shape=chord,wheel=1R")
    assert r.returncode == 0, r.stderr
    assert ("defects           polygon on 2L (order=20, amplitude_mm=0.05); flat on 1R (length_mm=30, "
            "position_deg=120, shape=chord)") in r.stdout
    h = subprocess.run([EXE, "simulate", "--help"], capture_output=True, text=True, timeout=60)
    assert "--defect" in h.stdout


@pytest.mark.parametrize(
    "spec,needle",
    [
        ("polygon:order20", "expected key=value, got 'order20'"),
        (":order=20", "expected KIND"),
        ("polygon:", "nothing after ':'"),
        ("bogus:x=1", "unknown defect kind 'bogus'"),
        ("polygon:order=20,amp=0.1", "has no parameter 'amp'"),
        ("polygon:amplitude_mm=0.1", "needs parameter 'order'"),
        ("polygon:order=20,order=3,amplitude_mm=0.1", "'order' given twice"),
        ("polygon:order=20,amplitude_mm=nan", "amplitude_mm must be a finite number"),
        ("polygon:order=20,amplitude_mm=-1", "amplitude_mm must be >= 0, got -1"),
        ("eccentric:e_mm=1,wheel_radius=1", "'wheel_radius' is set from the vehicle"),
        ("flat:length_mm=30,wheel=9Q", "'9Q'"),
        ("measured:path=no_such_profile.csv", "no_such_profile.csv' does not exist"),
    ],
)
def test_bad_defect_option_one_line_error(spec, needle):
    test_bad_input_one_line_error(["--speed", "30", "--model", "vertical", "--distance", SHORT, "--defect", spec],
                                  needle)


def test_parse_defect_values():
    from trackdamage.cli.cmd_simulate import parse_defect

    d = parse_defect("polygon:order=20,amplitude_mm=5e-2,phase_deg=-30.5", "3R")
    assert d == {"kind": "polygon", "wheel": "3R", "order": 20, "amplitude_mm": 0.05, "phase_deg": -30.5}
    assert isinstance(d["order"], int) and isinstance(d["amplitude_mm"], float)
    assert parse_defect(" flat : length_mm = 30 , shape = chord , wheel = 2L ", "1R") == {
        "kind": "flat", "wheel": "2L", "length_mm": 30, "shape": "chord"}


def test_defect_option_adds_to_the_config_files_defects(tmp_path):
    cfg = tmp_path / "run.toml"
    cfg.write_text(f'model = "vertical"\ndistance_m = {SHORT}\nirregularity = "none"\nwheel = "2R"\n\n'
                   '[[defects]]\nkind = "polygon"\nwheel = "1L"\norder = 10\namplitude_mm = 0.02\n')
    r = _run("--config", str(cfg), "--defect", "eccentric:e_mm=0.3,phase_deg=90")
    assert r.returncode == 0, r.stderr
    assert ("defects           polygon on 1L (order=10, amplitude_mm=0.02); eccentric on 2R (e_mm=0.3, "
            "phase_deg=90)") in r.stdout
