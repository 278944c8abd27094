"""Running stability of the full model (Table A1 locomotive, S1002 on 60E2 1:40, straight perfect track).

References: the issue's requirement (no hunting up to at least 90 km/h); the textbook result that the linear
critical speed of a bogie vehicle falls as the equivalent conicity rises (Wickens, *Fundamentals of Rail Vehicle
Dynamics*, 2003, ch. 4; critical speed ~ 1/sqrt(conicity) for the kinematic mode), checked with S1002 on 60E1 (conicity
0.17 at 3 mm, 0.35 at 1 mm) against 60E2 (0.07). Method: :mod:`trackdamage.analysis.stability`.

Measured (engine-2.2.0, lateral track from the continuous rail): non-linear 228 km/h on 60E2 and 305 km/h on 60E1,
linear 315 and 251 km/h (`pytest -s -m slow` prints the scans). Measured (engine-2.1.0, rails with roll): the lowest speed at which a 4 mm
lateral perturbation stops decaying over 240 m is 528 km/h with 60E2 and 95 km/h with 60E1 (engine-2.0.0, without
rail roll, by plain bisection over 120 m: 578 and 331). On 60E1 what sets in at 95-100 km/h is a small-amplitude
limit cycle (about 1 mm of lateral shift of the leading wheelset, dt-converged: 0.05 and 0.025 ms agree to 1 um),
which the high conicity of S1002/60E1 at small amplitudes (0.35 at 1 mm) and the rail roll favour: with a 4x stiffer
rail roll (pad width 0.3 m instead of the 150 mm foot) the same run decays to 0.14 mm at 100 km/h. The rail roll
stiffness is a modelling choice (Table A1 gives none), see ye2021_moving_track.toml.
"""

from __future__ import annotations

import pytest

from importlib import resources

from trackdamage.analysis.stability import critical_speed, lateral_decay


def test_perturbation_dies_out_at_90_kmh():
    assert lateral_decay(90.0, distance_m=80.0) < 0.7


def _track_60e1(tmp_path):
    src = (resources.files("trackdamage.params") / "ye2021_moving_track.toml").read_text()
    p = tmp_path / "track_60e1.toml"
    p.write_text(src.replace('rail_profile = "60E2"', 'rail_profile = "60E1"'))
    return str(p)


@pytest.mark.slow
def test_critical_speed_above_90_kmh_and_lower_on_the_higher_conicity_rail(tmp_path):
    """The non-linear critical speed (4 mm perturbation, 240 m) is above 90 km/h on both rails; the textbook trend
    (linear critical speed falls as the conicity rises) is checked on the LINEAR critical speed, the quantity it is
    about: engine-2.2.0 measured 315 km/h on 60E2 and 251 km/h on 60E1 linear, but 228 and 305 km/h non-linear (on
    60E1 a near-neutral decay, 0.88-0.98 over 240 m, from 160 to 300 km/h: the finite-amplitude behaviour of that
    pair's contact jump at 0.2 mm, docs/engine.md)."""
    from trackdamage.analysis.modal import linear_critical_speed
    from trackdamage.config import RunConfig

    track_e1 = _track_60e1(tmp_path)
    v_e2, ev_e2 = critical_speed(100.0, 500.0, tol_kmh=10.0, n_scan=8, distance_m=240.0)
    v_e1, ev_e1 = critical_speed(80.0, 400.0, tol_kmh=10.0, n_scan=16, distance_m=240.0, track=track_e1)
    print("60E2", v_e2, ev_e2)
    print("60E1", v_e1, ev_e1)
    assert v_e2 > 90.0 and v_e1 > 90.0
    lin_e2 = linear_critical_speed(10.0, 600.0, tol_kmh=5.0, n_scan=12)[0]
    lin_e1 = linear_critical_speed(10.0, 600.0, tol_kmh=5.0, n_scan=12, config=RunConfig(track=track_e1))[0]
    print("linear", lin_e2, lin_e1)
    assert lin_e1 < lin_e2
