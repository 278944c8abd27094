"""The built-in curved layout (trackdamage.track.curve) in runs of the full model.

* Steady curving balances the uncompensated load: the wheels' mean lateral forces on the rails (the summary's
  ``Y_mean_kN_all``) add up to M (g sin c - V^2 / R cos c) (Newton in the track-following frame; Knothe & Stichel,
  *Rail Vehicle Dynamics*, 2017, ch. 7), within 3 %, and to ~0 at the balance speed.
* The cant deficiency key is EN 13803's 1500 V^2/(g R) - h.
* A right-hand curve mirrors a left-hand one on perfect track (each wheel's mean Y swaps with its partner's).
* A record too short to reach the steady curve is refused in one line.
"""

from __future__ import annotations

import math

import pytest

from trackdamage import InputError, RunConfig
from trackdamage.simulation import Simulation
from trackdamage.track.curve import balance_speed, cant_angle, cant_deficiency_mm

G = 9.81
BASE = dict(distance_m=110.0, irregularity="none", transition_m=30.0)


def _rail_force(summary) -> float:
    """Sum over the wheels of the mean lateral force on the rails (N, + left): Y is + toward each wheel's field
    side, i.e. + left for a left wheel and + right for a right wheel."""
    return sum((1.0 if w.endswith("L") else -1.0) * y * 1e3 for w, y in summary["Y_mean_kN_all"].items())


def _expected(summary, radius: float, cant_mm: float, direction: str = "left") -> float:
    sign = 1.0 if direction == "left" else -1.0
    V = summary["speed_kmh"] / 3.6
    c = sign * cant_angle(cant_mm)
    return summary["vehicle_mass_kg"] * (G * math.sin(c) - V * V * sign / radius * math.cos(c))


@pytest.fixture(scope="module")
def deficient():
    cfg = RunConfig(speed_kmh=70.0, curve_radius_m=600.0, cant_mm=60.0, **BASE)
    return Simulation(cfg).run().summary


def test_steady_curve_balances_the_uncompensated_load(deficient):
    s = deficient
    expected = _expected(s, 600.0, 60.0)
    assert expected < -15e3
    assert _rail_force(s) == pytest.approx(expected, rel=0.03)
    assert s["cant_deficiency_mm"] == pytest.approx(cant_deficiency_mm(70 / 3.6, 600.0, 60.0), rel=1e-12)
    assert s["cant_deficiency_mm"] == pytest.approx(1500 * (70 / 3.6) ** 2 / (G * 600.0) - 60.0, rel=1e-12)
    # the outer (right) wheels carry the lateral load; the window is the steady curve, the entry is kept apart
    assert s["Y_mean_kN_all"]["1R"] > s["Y_mean_kN_all"]["1L"]
    assert s["window_start_m"] > s["settling_m"] and set(s["transition"]) == {"Y_over_Q_2m", "sum_Y_2m_kN",
                                                                            "Y_max_kN", "Q_max_kN"}


def test_at_the_balance_speed_the_lateral_load_vanishes(deficient):
    v = balance_speed(600.0, 60.0) * 3.6
    s = Simulation(RunConfig(speed_kmh=v, curve_radius_m=600.0, cant_mm=60.0, **BASE)).run().summary
    c = cant_angle(60.0)  # EN 13803's linear formula against the exact balance g tan(c) = V^2/R: 1500 (tan c - sin c)
    assert s["cant_deficiency_mm"] == pytest.approx(1500.0 * (math.tan(c) - math.sin(c)), rel=1e-9)
    assert abs(_rail_force(s)) < 0.05 * abs(_expected(deficient, 600.0, 60.0))


def test_a_right_hand_curve_mirrors_a_left_hand_one(deficient):
    s = Simulation(RunConfig(speed_kmh=70.0, curve_radius_m=600.0, cant_mm=60.0, curve_direction="right",
                             **BASE)).run().summary
    assert _rail_force(s) == pytest.approx(_expected(s, 600.0, 60.0, "right"), rel=0.03)
    for i in range(1, 5):
        assert s["Y_mean_kN_all"][f"{i}L"] == pytest.approx(deficient["Y_mean_kN_all"][f"{i}R"], abs=0.3)


def test_a_record_that_ends_before_the_steady_curve_is_one_clear_error():
    with pytest.raises(InputError, match=r"ends before the steady curve.*need distance_m >= "):
        Simulation(RunConfig(speed_kmh=70.0, curve_radius_m=600.0, cant_mm=60.0, distance_m=40.0))
    with pytest.raises(InputError, match="tangent-track model"):
        Simulation(RunConfig(speed_kmh=70.0, curve_radius_m=600.0, distance_m=120.0, model="vertical"))


@pytest.fixture(scope="module")
def radius_sweep():
    """Left-hand curves without irregularity: R = 150 m (no cant, 40 km/h) and 250/400/600 m (60 mm, 70 km/h
    apart from 250 m: no cant, 40 km/h); each run's summary and its 1R flange-zone normal force."""
    out = {}
    for R, h, v in ((150.0, 0.0, 40.0), (250.0, 0.0, 40.0), (400.0, 60.0, 70.0), (600.0, 60.0, 70.0)):
        res = Simulation(RunConfig(speed_kmh=v, curve_radius_m=R, cant_mm=h, distance_m=110.0, irregularity="none",
                                   transition_m=30.0)).run()
        d = res.histories.t * (v / 3.6)
        steady = d >= res.summary["window_start_m"]
        flange = res.histories.output("N_flange")[steady, 1]  # wheel index 1 = 1R
        out[R] = (res.summary, float(flange.mean()))
    return out


def test_tight_curves_wear_the_leading_outer_wheel(radius_sweep):
    """The textbook picture of curving (Iwnicki (ed.), Handbook of Railway Vehicle Dynamics, 2006, ch. 8; Burstow's
    Tgamma bands, above ~65-175 J/m wear dominates over RCF): the leading outer wheel (1R in a left-hand curve)
    runs on its flange in tight curves and carries the largest lateral force and wear number; both fall steeply with
    the radius. Measured (engine-2.2.0): Tgamma_mean of 1R 383, 222, 75, 4 J/m at R = 150, 250, 400, 600 m."""
    tg = {R: s["Tgamma_mean_J_per_m"] for R, (s, _) in radius_sweep.items()}
    assert tg[150.0] > tg[250.0] > tg[400.0] > tg[600.0]
    assert tg[150.0] > 175.0 > tg[600.0]  # wear-dominated in the tight curve, not in the wide one
    s150, flange150 = radius_sweep[150.0]
    assert flange150 > 5e3 and radius_sweep[600.0][1] < 0.1 * flange150  # flange contact in the tight curve only
    y = s150["Y_mean_kN_all"]
    assert max(y, key=y.get) in ("1R", "3R") and y["1R"] > 2 * abs(y["1L"])  # leading outer wheels of each bogie
    for R, (s, _) in radius_sweep.items():
        assert s["Y_over_Q_2m"] < 0.8, (R, s["Y_over_Q_2m"])  # EN 14363 limit (R >= 250 m) kept
