"""The engine reproduces its golden runs (tests/regression/golden_runs.py) to 1e-9 relative, key by key."""

import json

import pytest

from golden_runs import GOLDEN, comparable, mismatches, run_case

RECORDS = json.loads(GOLDEN.read_text())


@pytest.mark.parametrize("rec", RECORDS, ids=lambda r: "{model}-{flat_length_mm:g}mm-{irregularity}-{speed_kmh:g}".format(**r["case"]))
def test_golden_run(rec):
    m = mismatches(rec["summary"], comparable(run_case(rec["case"])))
    assert not m, "\n".join(m)
