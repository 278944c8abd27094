"""The generic wheel-centre envelope (trackdamage.defects.envelope) against closed forms and the WheelFlat table.

References:

* Chord flat: the centre pivots about the flat's edges, h = R cos(θ0 − |φ|) for |φ| < θ0, sin θ0 = L/(2R) (exact
  geometry; module docstring of trackdamage.defects.flat).
* Haversine flat (Eq. 1 of Ye et al. 2021): the WheelFlat table (an independent direct maximisation over the flat's
  profile samples) and its bridged largest drop ≈ 0.972 d (small-angle value, same docstring).
* Polygon Δr = A cos(nφ + ψ) (Nielsen & Johansson 2000): expanding h(φ) = max_θ (R + Δr(θ)) cos(θ − φ) about
  θ = φ gives θ* − φ = Δr'/R and h = R + Δr + Δr'²/(2R) + ..., so drop = −Δr − Δr'²/(2R) + ...: the drop is −Δr to
  O(n²A²/R), and the next term is smaller by O(ε), ε = n²A/R. The wheel follows its profile everywhere (no
  bridging) while the profile is convex; the curvature of a polar curve is
  κ = (r² + 2r'² − r r'')/(r² + r'²)^(3/2) (standard; e.g. Thomas' *Calculus*, the chapter on polar coordinates),
  whose numerator at a valley (r = R − A, r' = 0, r'' = n²A) is (R − A)(R − A − n²A): the polygon
  is convex, and the valley touches the rail, iff A(n² + 1) <= R; above that it is bridged (drop < A at the valley).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from trackdamage.defects import WheelFlat, defect_table, make_defect, register_defect, unregister_defect
from trackdamage.defects.envelope import REFINE, THETA_POINTS, wheel_centre_drop
from trackdamage.defects.flat import PROFILE_POINTS

R = 0.625
DTH = 2 * math.pi / THETA_POINTS


def test_chord_flat_envelope_is_the_pivot_about_the_edges():
    L = 0.04
    flat = make_defect("flat", wheel_radius=R, length_mm=L * 1e3, shape="chord")
    th0 = math.asin(L / (2 * R))
    x = np.linspace(-1.5 * R * th0, 1.5 * R * th0, 3001)
    phi = x / R
    exact = R - np.where(np.abs(phi) < th0, R * np.cos(th0 - np.abs(phi)), R)
    got = wheel_centre_drop(flat, R, x)
    # the support point is the flat's edge (a kink of the profile); the refined search lands within half a sub-step
    # DTH/REFINE of it, where the slope of r(θ) cos(θ − φ) is at most R sin(2θ0)
    tol = R * math.sin(2 * th0) * DTH / (2 * REFINE)
    assert np.max(np.abs(got - exact)) <= tol
    assert tol < 1e-4 * (R - R * math.cos(th0))  # the tolerance is small against the sagitta
    assert got.max() == pytest.approx(R - R * math.cos(th0), rel=0, abs=tol)


@pytest.mark.parametrize("length_mm", [10.0, 40.0, 80.0])
def test_haversine_generic_envelope_matches_the_wheelflat_table(length_mm):
    wf = WheelFlat(length_mm * 1e-3, R, "haversine")
    flat = make_defect("flat", wheel_radius=R, length_mm=length_mm)
    generic = defect_table([flat, make_defect("polygon", order=1, amplitude_mm=0.0)], R)  # two defects: generic
    assert generic.x0 < wf.table_rolled[0] and generic.drop[0] == generic.drop[-1] == 0.0
    # linear interpolation errs by at most ds²/8 max|drop''| (each table); max|drop''| <= max|Δr''| in the rolled
    # distance = (d/2)(2π/L)² (the envelope is smoother than the profile). The maximum over samples of spacing Δ
    # errs by at most K (Δ/2)²/2, K = max|d²/dθ² r(θ) cos(θ − φ)| <= R + Rπ²/8 + O(d) < 3R: WheelFlat's samples
    # (Δ = 2 θ_half/(PROFILE_POINTS − 1)) and the refined search (Δ = DTH/REFINE)
    d = wf.depth
    curv = 0.5 * d * (2 * math.pi / wf.length) ** 2
    spacing = wf.length / R / (PROFILE_POINTS - 1)
    tol = (generic.ds**2 + wf.table_step**2) / 8 * curv + 3 * R / 8 * (spacing**2 + (DTH / REFINE) ** 2)
    assert np.max(np.abs(generic.drop_at(wf.table_rolled) - wf.table_drop)) <= tol
    assert np.max(np.abs(wf.drop_at(generic.rolled) - generic.drop)) <= tol
    assert tol < 3e-6 * d
    assert generic.max_drop / d == pytest.approx(0.972, abs=5e-4)  # bridged: not d


def test_user_registered_eq1_flat_gives_the_builtin_table():
    class MyFlat:  # Eq. 1 of Ye et al. (2021) written by a user, as in docs/_parts/defect.md
        def __init__(self, length_mm, wheel_radius):
            self.L, self.R = length_mm * 1e-3, wheel_radius

        def radius_deviation(self, phi):
            x = self.R * np.asarray(phi) + self.L / 2  # arc length from the flat's start
            d = self.L**2 / (16 * self.R)
            return np.where((x >= 0) & (x <= self.L), -0.5 * d * (1 - np.cos(2 * np.pi * x / self.L)), 0.0)

    register_defect("test_my_flat", MyFlat)
    try:
        mine = defect_table([make_defect("test_my_flat", wheel_radius=R, length_mm=40.0)], R)
    finally:
        unregister_defect("test_my_flat")
    wf = WheelFlat(0.04, R)
    assert np.max(np.abs(mine.drop_at(wf.table_rolled) - wf.table_drop)) <= 1e-6 * wf.depth
    assert np.max(np.abs(wf.drop_at(mine.rolled) - mine.drop)) <= 1e-6 * wf.depth


@pytest.mark.parametrize("amplitude_mm", [0.05, 0.5])
def test_small_polygon_drop_is_minus_the_radius_deviation(amplitude_mm):
    n, a, psi = 20, amplitude_mm * 1e-3, math.radians(30.0)
    poly = make_defect("polygon", order=n, amplitude_mm=amplitude_mm, phase_deg=30.0)
    x = np.linspace(-math.pi * R, math.pi * R, 4001)
    phi = x / R
    dr, dr1 = a * np.cos(n * phi + psi), -n * a * np.sin(n * phi + psi)
    got = wheel_centre_drop(poly, R, x)
    second = n**2 * a**2 / (2 * R)
    eps = n**2 * a / R
    assert np.max(np.abs(got + dr)) <= second * (1 + eps)
    assert np.max(np.abs(got - (-dr - dr1**2 / (2 * R)))) <= eps * second
    assert np.max(np.abs(got - (-dr - dr1**2 / (2 * R)))) < 0.2 * np.max(np.abs(got + dr))  # the expansion matters


@pytest.mark.parametrize(("ratio", "bridged"), [(0.8, False), (0.99, False), (1.01, True), (1.25, True), (5.0, True)])
def test_polygon_bridges_exactly_above_the_convexity_limit(ratio, bridged):
    n = 20
    a = ratio * R / (n**2 + 1)
    poly = make_defect("polygon", order=n, amplitude_mm=a * 1e3)
    crest, valley = wheel_centre_drop(poly, R, np.array([0.0, math.pi / n * R]))
    assert crest == pytest.approx(-a, rel=0, abs=1e-15)  # a crest always carries the wheel
    if bridged:
        assert valley < a - 1e-9
        assert valley <= R - (R + a) * math.cos(math.pi / n)  # at most the drop of resting on the two next crests
    else:
        assert valley == pytest.approx(a, rel=0, abs=1e-15)


def test_high_order_polygon_table_bridges_and_spans_the_circumference():
    n, a = 100, 0.1e-3  # A(n² + 1)/R = 1.6: bridged
    tab = defect_table([make_defect("polygon", order=n, amplitude_mm=0.1)], R)
    assert tab.x0 == -math.pi * R and tab.x0 + (tab.n - 1) * tab.ds == pytest.approx(math.pi * R, rel=1e-14)
    assert tab.drop[0] == tab.drop[-1]
    assert tab.drop.min() == pytest.approx(-a, rel=1e-12)
    assert tab.max_drop < 0.9 * a
    x = np.linspace(-3.0, 3.0, 301)
    assert np.max(np.abs(tab.drop_at(x) - tab.drop_at(x + tab.period))) <= 1e-15


def test_defects_on_one_wheel_add_their_deviations():
    one = defect_table([make_defect("polygon", order=12, amplitude_mm=0.3)], R, points=1025)
    two = defect_table([make_defect("polygon", order=12, amplitude_mm=0.1),
                        make_defect("polygon", order=12, amplitude_mm=0.2)], R, points=1025)
    assert np.max(np.abs(one.drop - two.drop)) <= 1e-15
    flat_and_poly = defect_table([make_defect("flat", wheel_radius=R, length_mm=40.0),
                                  make_defect("polygon", order=12, amplitude_mm=0.1, phase_deg=180.0)], R)
    assert flat_and_poly.x0 == -math.pi * R  # the sum is all around the wheel
    assert flat_and_poly.drop_at(0.0) > WheelFlat(0.04, R).max_drop  # the flat sits in a valley of the polygon
