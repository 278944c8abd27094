"""One engine run per new wheel-defect kind (vertical model, 15 m, smooth track): the defect's wheel responds, the
other wheels much less or not at all.

The engine switches a wheel's defect on at the settling distance with φ = π at the bottom (the flat's middle half a
revolution later), so a defect whose drop is not zero at φ = π starts with a step; the defects here are placed so that
their drop there is zero (eccentric phase 90°, polygon phase 90°, a flat at 120°), and the forces are read after 8 m.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import trackdamage as td
from trackdamage.simulation import Simulation

BASE = dict(speed_kmh=60.0, distance_m=15.0, irregularity="none")
FROM_M = 8.0


def _q_range(defects):
    """Peak-to-peak of every wheel's normal force (kN) after FROM_M, and the run's summary."""
    res = Simulation(td.RunConfig(defects=defects, **BASE), model="vertical").run()
    ds = res.dataset
    q = ds.normal_force.values[ds.distance.values >= FROM_M] / 1e3
    return dict(zip(ds.wheel.values.tolist(), q.max(axis=0) - q.min(axis=0))), res.summary


@pytest.fixture(scope="module")
def round_wheels():
    return _q_range([])


def test_round_wheels_are_steady(round_wheels):
    rng, _ = round_wheels
    assert max(rng.values()) < 0.05


def test_eccentric_wheel(round_wheels):
    """A 1 mm eccentricity on 1R: 1R's force swings with the revolution (4.2 Hz at 60 km/h), the most of all wheels;
    at that low frequency it moves the bogie, so 1L and bogie 1 respond too, the other bogie's wheels far less."""
    rng, s = _q_range([{"kind": "eccentric", "wheel": "1R", "e_mm": 1.0, "phase_deg": 90.0}])
    assert rng["1R"] > 2.0 and rng["1R"] == max(rng.values())
    assert max(rng[w] for w in ("3L", "3R", "4L", "4R")) < 0.25 * rng["1R"]
    assert s["Q_kN"] > round_wheels[1]["Q_kN"] + 1.0


def test_flat_at_a_position(round_wheels):
    """A 30 mm flat at 120° on 1R: the impact on 1R, the other wheelsets untouched."""
    rng, s = _q_range([{"kind": "flat", "wheel": "1R", "length_mm": 30.0, "position_deg": 120.0}])
    assert rng["1R"] > 100.0 and s["Q_kN"] > 1.5 * s["Q_static_kN"]
    assert max(rng[w] for w in ("2L", "2R", "3L", "3R", "4L", "4R")) < 0.05 * rng["1R"]


def test_measured_polygon_runs_as_the_polygon(tmp_path, round_wheels):
    """A measured file of a 20th-order 0.05 mm polygon on 1R loads 1R as the polygon itself does (1440 samples: with
    720 the kinks of the linear interpolant every 0.5° add 1.7 % to the peak-to-peak force, with 1440 0.4 %)."""
    phi = 2 * math.pi * np.arange(1440) / 1440
    dr_mm = 0.05 * np.cos(20 * phi + math.radians(90.0))
    f = tmp_path / "poly.csv"
    f.write_text("angle_deg,dr_mm\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(np.degrees(phi), dr_mm)))
    meas, sm = _q_range([{"kind": "measured", "wheel": "1R", "path": str(f)}])
    poly, sp = _q_range([{"kind": "polygon", "wheel": "1R", "order": 20, "amplitude_mm": 0.05, "phase_deg": 90.0}])
    assert meas["1R"] > 2.0 and max(meas[w] for w in meas if w != "1R") < 0.05 * meas["1R"]
    assert meas["1R"] == pytest.approx(poly["1R"], rel=0.02)
    assert sm["Q_kN"] == pytest.approx(sp["Q_kN"], rel=0.002)
