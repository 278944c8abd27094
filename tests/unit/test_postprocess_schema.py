"""The run-summary schema (issue 11): one entry per key, the typed RunSummary, and the consumers that read it
(README's key list, the ``simulate`` printout, the campaign table's units). No engine runs here: the keys a real
run produces are checked against the schema in test_postprocess_identity.py."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from trackdamage.errors import InputError
from trackdamage.postprocess import schema as S
from trackdamage.postprocess.schema import SUMMARY_SCHEMA, RunSummary, keys_for, unit

README = Path(__file__).resolve().parents[2] / "README.md"


def fake_summary(model: str) -> dict:
    """A summary of ``model`` with a value of the right kind for every key (numbers distinct per key)."""
    out = {}
    for i, k in enumerate(keys_for(model)):
        e = S.entry(k)
        if k != e.key:
            out[k] = 0.01 * (i + 1)
        elif e.kind == "str":
            out[k] = model if k == "model" else f"text{i}"
        elif e.kind == "int":
            out[k] = i + 1
        elif e.kind == "mapping":
            out[k] = {"a": float(i), "b": float(i) + 0.5}
        else:
            out[k] = 1.5 * (i + 1)
    return out


def test_every_entry_has_a_unit_description_and_definition():
    keys = [e.key for e in SUMMARY_SCHEMA]
    assert len(keys) == len(set(keys))
    for e in SUMMARY_SCHEMA:
        assert e.description and e.definition and set(e.models) <= {"full", "vertical"} and e.models
        assert e.kind in S.KINDS and (e.per is not None) == (e.kind == "mapping")
        assert not (e.ci95 and e.kind != "float")
    assert unit("Q_kN") == unit("Q_kN_ci95") == "kN"
    assert unit("R_cf") == "1e-5 per axle passage" and unit("Tgamma_J_per_m") == "J/m"
    assert unit("Y_over_Q_2m") == "1" and unit("gauge_widening_mm") == "mm" and unit("sim_s") == "s"


def test_ci95_companions_are_declared_once_by_a_flag():
    full = keys_for("full")
    assert "Q_kN_ci95" in full and "Y_over_Q_2m_ci95" not in full
    assert all(k[:-5] in full and S.entry(k[:-5]).ci95 for k in full if k.endswith("_ci95"))
    with pytest.raises(InputError, match="Y_over_Q_ci95"):
        unit("Y_over_Q_ci95")


def test_models_differ_by_the_lateral_keys():
    full, vert = set(keys_for("full")), set(keys_for("vertical"))
    assert vert < full
    assert {"Y_kN", "sum_Y_2m_kN_all", "Y_qst_kN_all", "R_cf_nospin_ci95", "gauge_widening_mm"} <= full - vert
    with pytest.raises(InputError, match="'hybrid'"):
        keys_for("hybrid")


@pytest.mark.parametrize("model", ["full", "vertical"])
def test_run_summary_round_trips_and_iterates_with_units(model):
    d = fake_summary(model)
    s = RunSummary.from_dict(d)
    assert s.as_dict() == d and list(s.as_dict()) == list(d) and len(s) == len(d)
    triples = list(s)
    assert [k for k, _, _ in triples] == list(d)
    assert all(u == unit(k) and v == d[k] for k, v, u in triples)
    assert s.unit("T_cf") == "N^3 per wheel revolution" and s["Q_kN"] == d["Q_kN"] and "Q_kN" in s


def test_run_summary_is_read_only():
    s = RunSummary.from_dict(fake_summary("full"))
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.model = "vertical"  # type: ignore[misc]
    with pytest.raises(TypeError):
        s.values["Q_kN"] = 0.0  # type: ignore[index]
    with pytest.raises(TypeError):
        s.values["Y_qst_kN_all"]["a"] = 0.0  # type: ignore[index]
    d = s.as_dict()
    d["Y_qst_kN_all"]["a"] = -1.0
    assert s["Y_qst_kN_all"]["a"] != -1.0


def test_run_summary_refuses_unknown_missing_and_mistyped_keys():
    d = fake_summary("vertical")
    with pytest.raises(InputError, match="'Y_kN'"):
        RunSummary.from_dict({**d, "Y_kN": 1.0})  # a full-model key in a vertical summary
    with pytest.raises(InputError, match="'bogus'"):
        RunSummary.from_dict({**d, "bogus": 1.0})
    short = {k: v for k, v in d.items() if k != "T_s"}
    with pytest.raises(InputError, match="T_s"):
        RunSummary.from_dict(short)
    assert "T_s" not in RunSummary.from_dict(short, strict=False)
    with pytest.raises(InputError, match="'k_rotations'"):
        RunSummary.from_dict({**d, "k_rotations": 2.5})
    with pytest.raises(InputError, match="'wheel'"):
        RunSummary.from_dict({**d, "wheel": 3})
    with pytest.raises(InputError, match="'model'"):
        RunSummary.from_dict({**d, "model": "hybrid"})
    assert math.isnan(RunSummary.from_dict({**d, "Q_kN_ci95": math.nan})["Q_kN_ci95"])


def test_readme_key_list_is_the_generated_block():
    text = README.read_text(encoding="utf-8")
    assert S.readme_block(text) == S.summary_keys_markdown()
    assert S.readme_with_summary_keys(text) == text
    for e in SUMMARY_SCHEMA:
        assert f"`{e.key}`" in S.summary_keys_markdown()
    with pytest.raises(InputError, match="summary-keys"):
        S.readme_block("no markers here")


def test_markdown_escapes_pipes_and_names_ci95_companions(monkeypatch):
    e = S.entry("Q_kN")
    monkeypatch.setattr(S, "SUMMARY_SCHEMA", (dataclasses.replace(e, description="a | b"),))
    md = S.summary_keys_markdown()
    assert "a \\| b" in md and "`Q_kN`, `Q_kN_ci95`" in md and md.count("\n") == 3


@pytest.mark.parametrize("model", ["full", "vertical"])
def test_simulate_printout_takes_its_units_from_the_schema(model, monkeypatch):
    from trackdamage.cli.cmd_simulate import summary_lines

    d = fake_summary(model)
    text = "\n".join(summary_lines(d))
    assert "1e-5 per axle passage" in text and "N^3 per wheel revolution" in text and " km/h" in text
    assert ("sum Y 2 m" in text) == (model == "full")
    patched = dict(S._BY_KEY)
    patched["R_cf"] = dataclasses.replace(S._BY_KEY["R_cf"], unit="furlongs")
    monkeypatch.setattr(S, "_BY_KEY", patched)
    assert "furlongs" in "\n".join(summary_lines(d))


def test_campaign_table_units_come_from_the_schema():
    from trackdamage.campaign.table import R_CF_TABLE_COLUMN, _units_of, table_to_dataset

    assert _units_of("Q_kN") == "kN" and _units_of("Q_kN_sd") == "kN" and _units_of("Q_kN_ci95_within") == "kN"
    assert _units_of("R_cf") == _units_of(R_CF_TABLE_COLUMN) == "1e-5 per axle passage"
    assert _units_of("T_cf_ci95") == "N^3 per wheel revolution" and _units_of("summary_speed_kmh") == "km/h"
    assert _units_of("wheel") is None and _units_of("seed") is None and _units_of("q_TS") is None
    table = pd.DataFrame({"role": ["design"] * 4, "speed_kmh": [30.0, 30.0, 60.0, 60.0],
                          "flat_length_mm": [0.0, 10.0, 0.0, 10.0], "status": ["done"] * 4,
                          "T_s": np.arange(4.0), "R_cf": np.arange(4.0)})
    ds = table_to_dataset(table, ("speed_kmh", "flat_length_mm"))
    assert ds["T_s"].attrs["units"] == "N^1.21" and ds["R_cf"].attrs["units"] == unit("R_cf")
    assert ds["speed_kmh"].attrs["units"] == "km/h"
