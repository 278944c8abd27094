"""``trackdamage modes`` end to end: the JSON schema, the root-locus plot, one-line errors before any computation."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

EXE = str(Path(sys.executable).parent / "trackdamage")


def _run(*args, timeout=300):
    return subprocess.run([EXE, "modes", *args], capture_output=True, text=True, timeout=timeout)


def test_json_modes_and_root_locus_plot(tmp_path):
    png = tmp_path / "locus.png"
    r = _run("--speed", "90", "--max-hz", "12", "--json", "--plot", str(png), "--speeds", "60,120")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert set(out) == {"speed_kmh", "modes"} and out["speed_kmh"] == 90
    assert out["modes"], "no mode below 12 Hz"
    kinds = {"lateral", "yaw", "roll", "bounce", "pitch", "longitudinal", "spin"}
    for m in out["modes"]:
        assert set(m) == {"frequency_hz", "damping_ratio", "body", "kind"}
        assert 0.0 <= m["frequency_hz"] < 12.0 and -1.0 <= m["damping_ratio"] <= 1.0 and m["kind"] in kinds
    freqs = [m["frequency_hz"] for m in out["modes"]]
    assert freqs == sorted(freqs)
    # the carbody's bounce on the secondary springs is among them (about 2.4 Hz with Table A1)
    assert any(m["body"] == "carbody" and m["kind"] == "bounce" for m in out["modes"])
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_input_is_one_error_line_and_a_bad_plot_path_fails_before_computing(tmp_path):
    for args in (["--speed", "-5"], ["--speed", "nan"], ["--speed", "90", "--max-hz", "0"],
                 ["--speed", "90", "--speeds", "30,x", "--plot", str(tmp_path / "a.png")],
                 ["--speed", "90", "--speeds", "30"]):
        r = _run(*args)
        assert r.returncode == 2 and r.stderr.startswith("error: ") and len(r.stderr.splitlines()) == 1, (args, r)


def test_a_bad_plot_path_is_refused_before_the_model_is_built(tmp_path, monkeypatch, capsys):
    import pytest

    import trackdamage.analysis.modal as modal
    from trackdamage.cli import main

    def never(*a, **k):
        raise AssertionError("the model was built before the plot path was checked")

    monkeypatch.setattr(modal, "ModalModel", never)
    for bad in (tmp_path / "locus.xyz", tmp_path / "locus"):
        monkeypatch.setattr(sys, "argv", ["trackdamage", "modes", "--speed", "90", "--plot", str(bad)])
        with pytest.raises(SystemExit) as exc:
            main()
        err = capsys.readouterr().err
        assert exc.value.code == 2 and err.startswith("error: cannot write figure") and len(err.splitlines()) == 1
