"""The library of wheel defects: each kind's Δr against its closed form, its limits, the flat's position and the
measured-profile CSV reader (units, periodic interpolation, bad files)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from trackdamage.defects.envelope import FULL_POINTS, REFINE, THETA_POINTS
from trackdamage.defects import WheelFlat, defect_table, make_defect, read_profile_csv, wheel_centre_drop
from trackdamage.errors import InputError

R = 0.625
PHI = np.linspace(-math.pi, math.pi, 2001, endpoint=False)


# --- eccentric ------------------------------------------------------------------------------------------------------
def test_eccentric_is_the_offset_circle():
    """Points c + R(cos a, sin a) of a circle centred e off the axis, seen from the axis: their radius is R + Δr at
    their polar angle."""
    e, psi = 2e-3, math.radians(40.0)
    d = make_defect("eccentric", e_mm=e * 1e3, phase_deg=40.0, wheel_radius=R)
    a = np.linspace(0.0, 2 * math.pi, 997)
    x, y = e * math.cos(psi) + R * np.cos(a), e * math.sin(psi) + R * np.sin(a)
    np.testing.assert_allclose(d.radius_deviation(np.arctan2(y, x)), np.hypot(x, y) - R, rtol=0, atol=1e-15)
    assert d.radius_deviation(psi) == pytest.approx(e, abs=1e-16)  # the largest radius at ψ
    assert d.radius_deviation(psi + math.pi) == pytest.approx(-e, abs=1e-16)


@pytest.mark.parametrize("e_mm", [0.01, 0.5, 5.0])
def test_eccentric_first_order_limit(e_mm):
    """Δr − e cos(φ − ψ) = −e² sin²/(R + sqrt(R² − e² sin²)): of order e²/(2R), so Δr → e cos(φ − ψ) as e/R → 0;
    to first order it is the polygon of order 1, amplitude e and phase −ψ."""
    e = e_mm * 1e-3
    d = make_defect("eccentric", e_mm=e_mm, phase_deg=25.0, wheel_radius=R)
    poly = make_defect("polygon", order=1, amplitude_mm=e_mm, phase_deg=-25.0)
    diff = d.radius_deviation(PHI) - poly.radius_deviation(PHI)
    assert np.all(diff <= 1e-18)
    s2 = np.sin(PHI - math.radians(25.0)) ** 2
    np.testing.assert_allclose(diff, -e * e * s2 / (R + np.sqrt(R * R - e * e * s2)), rtol=1e-9, atol=1e-18)
    worst = e * e / (R + math.sqrt(R * R - e * e))  # at sin² = 1: e²/(2R) (1 + O(e²/R²))
    assert worst <= e * e / (2 * R) * (1 + e * e / R**2)
    assert np.max(np.abs(diff)) <= worst * (1 + 1e-9)
    assert np.max(np.abs(diff)) / e <= worst / e  # the relative error vanishes with e/R


def test_eccentric_centre_drop_is_exactly_minus_e_cos():
    """The support function of a disc: the axle's height above the rail is R + e cos(φ − ψ)."""
    e = 1.5e-3
    d = make_defect("eccentric", e_mm=1.5, phase_deg=-70.0, wheel_radius=R)
    drop = wheel_centre_drop(d, R, R * PHI[::10])
    np.testing.assert_allclose(drop, -e * np.cos(PHI[::10] + math.radians(70.0)), rtol=0, atol=1e-12)
    table = defect_table([d], R)
    assert table.x0 == pytest.approx(-math.pi * R) and table.max_drop == pytest.approx(e, rel=1e-6)
    assert np.all(make_defect("eccentric", e_mm=0.0, wheel_radius=R).radius_deviation(PHI) == 0.0)


@pytest.mark.parametrize("params,needle", [({"e_mm": -0.1}, "e_mm"), ({"e_mm": 700.0}, "e_mm"),
                                           ({"e_mm": float("nan")}, "e_mm"), ({"e_mm": 1, "phase_deg": "x"}, "phase")])
def test_eccentric_bad_input(params, needle):
    with pytest.raises(InputError, match=needle):
        make_defect("eccentric", wheel_radius=R, **params)


# --- the flat's position -------------------------------------------------------------------------------------------
def test_flat_at_position_zero_keeps_the_exact_table_bit_for_bit():
    wf = WheelFlat(0.04, R)
    for params in ({}, {"position_deg": 0.0}, {"position_deg": 360.0}):
        t = defect_table([make_defect("flat", length_mm=40, wheel_radius=R, **params)], R)
        assert np.array_equal(t.drop, wf.table_drop) and t.x0 == wf.table_rolled[0]


@pytest.mark.parametrize("pos", [90.0, -135.0, 179.0])
def test_flat_position_rotates_the_flat(pos):
    flat0 = make_defect("flat", length_mm=40, wheel_radius=R)
    d = make_defect("flat", length_mm=40, position_deg=pos, wheel_radius=R)
    p = math.radians(pos)
    assert d.position == pytest.approx(p, abs=1e-15)
    np.testing.assert_array_equal(d.radius_deviation(PHI), flat0.radius_deviation(PHI - d.position))
    t = defect_table([d], R)
    x = R * p + np.linspace(-0.03, 0.03, 601)
    wf = WheelFlat(0.04, R)
    # linear interpolation of the drop on the table's step: <= ds² max|drop''|/8, drop'' <= Δr'' <= 2π² d/L², and
    # <= ds |slope jump|/4 at the kink of the bridged middle when that is not on a grid point
    i, dd, ds0 = int(np.argmin(np.abs(wf.table_rolled))), wf.table_drop, wf.table_step
    kink = (dd[i + 1] - 2 * dd[i] + dd[i - 1]) / ds0  # slope jump of the exact table at the middle
    bound = t.ds**2 * math.pi**2 * wf.depth / (4 * 0.04**2) + t.ds * abs(kink) / 4 + 1e-6 * wf.depth
    assert np.max(np.abs(t.drop_at(x) - wf.drop_at(x - R * p))) < bound
    if abs(pos) < 170:  # the exact table, shifted
        assert np.array_equal(t.drop, wf.table_drop) and t.x0 == pytest.approx(wf.table_rolled[0] + R * p)
    else:  # the flat crosses ±πR: the generic envelope over the whole circumference (0.48 mm step)
        assert t.n == FULL_POINTS and bound < 0.02 * wf.depth


def test_two_flats_on_one_wheel_sit_apart():
    a = make_defect("flat", length_mm=40, wheel_radius=R)
    b = make_defect("flat", length_mm=20, shape="chord", position_deg=180.0, wheel_radius=R)
    t = defect_table([a, b], R)
    near0, nearpi = np.linspace(-0.03, 0.03, 301), math.pi * R + np.linspace(-0.02, 0.02, 301)
    hav, chord = WheelFlat(0.04, R), WheelFlat(0.02, R, "chord")
    # the whole-circumference table's step ds; interpolation bounds ds² max|drop''|/8 (haversine as above; chord:
    # circular arcs, drop'' <= 1/R, the kink at ±πR on a grid point), plus the envelope's search resolution where
    # the support point is the chord's corner: slope R sin θ0 times the fine angular step 2π/THETA_POINTS/REFINE
    assert t.n == FULL_POINTS
    bound_h = t.ds**2 * math.pi**2 * hav.depth / (4 * 0.04**2) + 1e-6 * hav.depth
    assert np.max(np.abs(t.drop_at(near0) - hav.drop_at(near0))) < bound_h
    bound_c = t.ds**2 / (8 * R) + R * (0.01 / R) * 2 * math.pi / THETA_POINTS / REFINE
    assert np.max(np.abs(t.drop_at(nearpi) - chord.drop_at(nearpi - math.pi * R))) < bound_c
    assert t.drop_at(0.5 * math.pi * R) == 0.0


# --- measured ------------------------------------------------------------------------------------------------------
def _write(path, header, x, y):
    path.write_text(header + "\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(x, y)), encoding="utf-8")
    return str(path)


N_POLY, A_POLY, PSI_POLY = 20, 0.05, 30.0  # order, amplitude (mm), phase (deg)


def _polygon_samples(n):
    phi = 2 * math.pi * np.arange(n) / n
    return phi, A_POLY * np.cos(N_POLY * phi + math.radians(PSI_POLY))  # rad, mm


def test_measured_units_agree(tmp_path):
    """The same profile in deg/mm, rad/m, position in m and in mm (on the nominal radius) and with a closing
    sample gives the same Δr."""
    phi, dr_mm = _polygon_samples(360)
    files = [_write(tmp_path / "a.csv", "angle_deg,dr_mm", np.degrees(phi), dr_mm),
             _write(tmp_path / "b.csv", "Angle [rad], dr (m)", phi, dr_mm * 1e-3),
             _write(tmp_path / "c.csv", "position_m,dr_m", R * phi, dr_mm * 1e-3),
             _write(tmp_path / "d.csv", "# a comment\nposition_mm,dr_mm,comment",
                    1e3 * R * phi, dr_mm),
             _write(tmp_path / "e.csv", "angle_deg,dr_mm", np.append(np.degrees(phi), 360.0),
                    np.append(dr_mm, dr_mm[0]))]
    ref = make_defect("measured", path=files[0], wheel_radius=R).radius_deviation(PHI)
    assert np.max(np.abs(ref)) > 0.9 * A_POLY * 1e-3
    for f in files[1:]:
        np.testing.assert_allclose(make_defect("measured", path=f, wheel_radius=R).radius_deviation(PHI), ref,
                                   rtol=1e-12, atol=1e-18)
    twice = make_defect("measured", path=files[0], scale=2.0, wheel_radius=R).radius_deviation(PHI)
    np.testing.assert_array_equal(twice, 2.0 * ref)


def test_measured_interpolates_periodically_through_the_samples(tmp_path):
    x, y = np.array([-90.0, 0.0, 90.0, 180.0]), np.array([0.0, -0.2, 0.0, 0.1])
    d = make_defect("measured", path=_write(tmp_path / "p.csv", "angle_deg,dr_mm", x, y), wheel_radius=R)
    np.testing.assert_allclose(d.radius_deviation(np.radians(x)), y * 1e-3, atol=1e-18)
    np.testing.assert_allclose(d.radius_deviation(np.radians([45.0, 225.0, -135.0, 360.0])),
                               [-0.1e-3, 0.05e-3, 0.05e-3, -0.2e-3], atol=1e-18)


@pytest.mark.parametrize("n", [360, 720])
def test_measured_polygon_reproduces_the_polygons_centre_drop(tmp_path, n):
    """Samples of A cos(nφ + ψ) at step h: the linear interpolant is within A n² h²/8 of it, and so is the
    wheel-centre drop (a maximum over the profile moves by no more than the profile)."""
    phi, dr_mm = _polygon_samples(n)
    meas = make_defect("measured", path=_write(tmp_path / "poly.csv", "angle_deg,dr_mm", np.degrees(phi), dr_mm),
                       wheel_radius=R)
    poly = make_defect("polygon", order=N_POLY, amplitude_mm=A_POLY, phase_deg=PSI_POLY)
    bound = A_POLY * 1e-3 * N_POLY**2 * (2 * math.pi / n) ** 2 / 8
    assert np.max(np.abs(meas.radius_deviation(PHI) - poly.radius_deviation(PHI))) <= bound
    tm, tp = defect_table([meas], R), defect_table([poly], R)
    assert tm.x0 == tp.x0 and tm.n == tp.n
    err = np.max(np.abs(tm.drop - tp.drop))
    assert err <= bound + 1e-10
    assert err < 0.02 * tp.max_drop


@pytest.mark.parametrize("content,needle", [
    (None, "does not exist"),
    ("", "is empty"),
    ("# only a comment\n", "is empty"),
    (b"\x00\x01\x02binary", "binary"),
    (b"angle_deg,dr_mm\n0,\xff\xfe\n", "not UTF-8"),
    ("angle,dr\n0,0\n90,0\n180,0\n270,0\n", "needs a header"),
    ("angle_deg,dr_mm\n0,0\n90,0\n", "at least 4"),
    ("angle_deg,dr_mm\n0,0\n90,0\n90,0.1\n180,0\n270,0\n", "not strictly increasing"),
    ("angle_deg,dr_mm\n0,0\n180,0\n90,0\n270,0\n", "not strictly increasing"),
    ("angle_deg,dr_mm\n0,0\n90,nan\n180,0\n270,0\n", "not finite"),
    ("angle_deg,dr_mm\n0,0\n90,oops\n180,0\n270,0\n", "bad dr_mm value 'oops'"),
    ("angle_deg,dr_mm\n0,0\n90\n180,0\n270,0\n", "<missing>"),
    ("angle_deg,dr_mm\n0,0\n90,0\n180,0\n270,0\n400,0\n", "more than one revolution"),
    ("angle_deg,dr_mm\n0,0\n90,0.1\n180,0\n270,0\n360,0.05\n", "does not close"),
    ("angle_deg,dr_mm\n0,0\n30,0.1\n60,0\n90,0\n", "open end"),
    ("angle_deg,dr_mm\n0,-700\n90,0\n180,0\n270,0\n", "whole wheel radius"),
])
def test_measured_bad_files_are_one_line_naming_the_file(tmp_path, content, needle):
    f = tmp_path / "bad.csv"
    if isinstance(content, bytes):
        f.write_bytes(content)
    elif content is not None:
        f.write_text(content, encoding="utf-8")
    with pytest.raises(InputError, match=needle) as exc:
        make_defect("measured", path=str(f), wheel_radius=R)
    msg = str(exc.value)
    assert "bad.csv" in msg and "\n" not in msg


def test_measured_reader_returns_one_revolution(tmp_path):
    f = _write(tmp_path / "r.csv", "angle_deg,dr_mm", [0.0, 90.0, 180.0, 270.0, 360.0], [0.1, 0.0, -0.1, 0.0, 0.1])
    ang, dr = read_profile_csv(f, R)
    np.testing.assert_allclose(ang, np.radians([0.0, 90.0, 180.0, 270.0]))
    np.testing.assert_allclose(dr, [1e-4, 0.0, -1e-4, 0.0])
    with pytest.raises(InputError, match="path"):
        make_defect("measured", path="", wheel_radius=R)
