"""Wheel–rail contact geometry of built-in profiles: contact point, rolling radius, contact angle, curvatures.

Frame (extends :mod:`trackdamage.profiles`): one wheel/rail pair of a wheelset, lateral coordinate ``Y`` measured
from the track centre line, positive toward this pair's field side, z up.  The pair is described in this local frame
for either side of the track (a left-hand pair is the mirror image).

* Wheel: the tape circle lies at ``Y_w0 = flange_back_spacing/2 + (distance flange back → tape circle)``
  (70 mm for S1002) **plus the wheelset's lateral displacement toward this pair's field side** ``shift``.
* Rail: the upright head is inclined by ``atan(inclination)`` with its top toward the track centre (rotation about
  the crown) and placed so that its gauge point — the point of the gauge face ``gauge_depth`` = 14 mm below the
  highest point of the inclined head — lies at ``Y = gauge/2`` (EN 13848-1 definition of track gauge).
* The contact point is where the vertical gap z_wheel − z_rail at equal Y is smallest (rigid profiles, wheelset
  not rolled, straight track).  There both surfaces have the same slope; the **contact angle** γ is the angle of that
  common tangent to the track plane, positive when the surface rises toward the field side (flange contact
  γ ≈ 60–70°).  The rolling radius is r = r_nominal − z_wheel(y_wheel).
* Curvatures are convex-positive (profiles module); the wheel's normal curvature in the rolling direction is
  cos γ / r (Meusnier's theorem for a surface of revolution); the straight rail has none.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..errors import InputError
from ..profiles.builtin import _rail_entry, _wheel_entry, rail_head_height, rail_head_limits, wheel_height
from ..validation import finite, positive

__all__ = ["TrackPair", "ContactPoint", "track_pair", "contact_point", "contact_points", "contact_point_at",
           "gap_function", "vertical_gap", "refine_gap_minimum", "contact_geometry_table", "equivalent_conicity", "equivalent_conicity_from_delta_r"]

GAUGE_DEPTH = 0.014  # m below the top of the rail (EN 13848-1)


@dataclass(frozen=True)
class TrackPair:
    """A built-in wheel profile over a built-in rail head placed by inclination and gauge (module docstring)."""

    wheel: str
    rail: str
    inclination: float  # tan of the rail inclination angle
    gauge: float  # m
    flange_back_spacing: float  # m
    wheel_radius: float  # nominal (tape-circle) radius, m
    y_tape: float  # Y of the tape circle of the centred wheelset, m
    y_crown: float  # Y of the rail crown (rotation centre), m
    z_top: float  # height of the highest point of the inclined head above the crown, m


@dataclass(frozen=True)
class ContactPoint:
    """Contact point of one wheel on its rail.

    ``y_wheel`` [m]: wheel-profile coordinate of the point; ``u_rail`` [m]: upright-rail-profile coordinate;
    ``Y`` [m]: track coordinate; ``gap`` [m]: minimum vertical gap for the reference wheel height (only its
    differences are meaningful); ``rolling_radius`` [m]; ``contact_angle`` [rad]; ``kappa_wheel``,
    ``kappa_rail`` [1/m]: lateral curvatures (convex positive); ``kappa_wheel_rolling`` = cos γ / r [1/m].
    """

    y_wheel: float
    u_rail: float
    Y: float
    gap: float
    rolling_radius: float
    contact_angle: float
    kappa_wheel: float
    kappa_rail: float
    kappa_wheel_rolling: float


def track_pair(wheel: str = "S1002", rail: str = "60E2", inclination: float = 1 / 40, gauge: float = 1.435,
               flange_back_spacing: float = 1.360, wheel_radius: float = 0.625) -> TrackPair:
    """Place a built-in wheel and rail as on a track with the given inclination and gauge (module docstring).

    Parameters
    ----------
    wheel : str, optional
        Name of the built-in wheel profile.
    rail : str, optional
        Name of the built-in rail profile.
    inclination : float, optional
        Rail inclination as a slope [1], in [0, 0.1].
    gauge : float, optional
        Track gauge [m].
    flange_back_spacing : float, optional
        Distance between the flange backs [m].
    wheel_radius : float, optional
        Nominal rolling radius at the tape circle [m].

    Returns
    -------
    TrackPair
    """
    wkey, (_, y_wmin, _) = _wheel_entry(wheel)
    rkey, _ = _rail_entry(rail)
    t = finite("inclination", inclination)
    if not 0.0 <= t <= 0.1:
        raise InputError(f"inclination must be between 0 and 0.1 (e.g. 1/40), got {inclination!r}")
    gauge = positive("gauge", gauge)
    fbs = positive("flange_back_spacing", flange_back_spacing)
    r0 = positive("wheel_radius", wheel_radius)
    if not 1.0 < gauge < 2.0 or not 0.9 < fbs < gauge:
        raise InputError(f"gauge {gauge!r} m / flange back spacing {fbs!r} m are not a plausible wheelset/track pair")
    alpha = math.atan(t)
    ca, sa = math.cos(alpha), math.sin(alpha)
    ue = rail_head_limits(rkey)

    def zr(u):
        z, _, _ = rail_head_height(rkey, u)
        return u * sa + z * ca

    # highest point of the inclined head: derivative sin(a) + z'(u) cos(a) = 0
    u_top = brentq(lambda u: sa + rail_head_height(rkey, u)[1] * ca, -0.02, 0.02, xtol=1e-14)
    z_top = zr(u_top)
    u_g = brentq(lambda u: zr(u) - (z_top - GAUGE_DEPTH), -ue, u_top, xtol=1e-14)
    y_g = u_g * ca - _z_upright(rkey, u_g) * sa
    y_crown = gauge / 2.0 - y_g
    y_tape = fbs / 2.0 - y_wmin
    return TrackPair(wkey, rkey, t, gauge, fbs, r0, y_tape, y_crown, z_top)


def _z_upright(rkey: str, u: float) -> float:
    return float(rail_head_height(rkey, u)[0])


def _rail_track(pair: TrackPair, u):
    """Track coordinates (Y, Z) and profile derivatives of the inclined rail at upright coordinate u."""
    alpha = math.atan(pair.inclination)
    ca, sa = math.cos(alpha), math.sin(alpha)
    z, d1, d2 = rail_head_height(pair.rail, u)
    return pair.y_crown + u * ca - z * sa, u * sa + z * ca, z, d1, d2


def vertical_gap(pair: TrackPair, u, shift: float):
    """Vertical gap [m] between wheel and rail above the rail-head point at upright coordinate ``u`` [m] (scalar or
    array), for a wheelset shifted laterally by ``shift`` [m]; inf where the wheel profile does not reach.

    Parameters
    ----------
    pair : TrackPair
        Wheel/rail pair from :func:`track_pair`.
    u : float or array_like
        Upright rail-head coordinate [m].
    shift : float
        Lateral wheel shift toward the field side [m].

    Returns
    -------
    float or numpy.ndarray
        Vertical gap [m].
    """
    Y, Z, _, _, _ = _rail_track(pair, u)
    yw = Y - pair.y_tape - shift
    _, (_, ymin, ymax) = _wheel_entry(pair.wheel)
    yw_c = np.clip(yw, ymin, ymax)
    zw, _, _ = wheel_height(pair.wheel, yw_c)
    g = zw - Z
    return np.where((yw < ymin) | (yw > ymax), np.inf, g)


def contact_point_at(pair: TrackPair, u: float, shift: float) -> ContactPoint:
    """The :class:`ContactPoint` (positions, rolling radius, contact angle, curvatures) with the rail-head point at
    upright coordinate ``u`` [m], for a wheelset shifted laterally by ``shift`` [m].

    Parameters
    ----------
    pair, shift : TrackPair, float
        As in :func:`vertical_gap` (units there).
    u : float
        Upright rail-head coordinate of the contact point [m].

    Returns
    -------
    ContactPoint
    """
    Y, Z, z, d1, d2 = _rail_track(pair, u)
    yw = Y - pair.y_tape - shift
    zw, w1, w2 = wheel_height(pair.wheel, yw)
    gamma = math.atan(pair.inclination) + math.atan(d1)
    r = pair.wheel_radius - zw
    k_r = -d2 / (1.0 + d1 * d1) ** 1.5
    k_w = w2 / (1.0 + w1 * w1) ** 1.5
    return ContactPoint(float(yw), float(u), float(Y), float(zw - Z), float(r), float(gamma), float(k_w),
                        float(k_r), float(math.cos(gamma) / r))


def gap_function(pair: TrackPair, shift: float = 0.0, n: int = 4001):
    """Sampled vertical gap (u, gap) over the rail head for a wheelset shifted by ``shift`` [m] (for plots/tests).

    Parameters
    ----------
    pair : TrackPair
        Wheel/rail pair from :func:`track_pair`.
    shift : float, optional
        Lateral wheel shift toward the field side [m].
    n : int, optional
        Number of samples over the rail head [1].

    Returns
    -------
    tuple of numpy.ndarray
        Rail-head coordinates u [m] and vertical gaps [m].
    """
    ue = rail_head_limits(pair.rail)
    u = np.linspace(-ue, ue, int(n))
    return u, vertical_gap(pair, u, shift)


def refine_gap_minimum(pair: TrackPair, u0: float, du: float, shift: float) -> tuple[float, float]:
    """(gap, u) of the gap's minimum within one grid step ``du`` of the sampled minimum at ``u0``.

    Nested uniform sampling (4 levels of 33 points, each level spanning two steps of the previous one: resolution
    ``du`` / 2^16 ≈ 0.4 nm for a 25 µm rail grid), then the vertex of the parabola through the best sample and its
    neighbours. Vectorised (a bounded Brent search needs ~12 scalar gap evaluations, 5x the cost).

    Parameters
    ----------
    pair, shift : TrackPair, float
        As in :func:`vertical_gap` (units there).
    u0 : float
        Rail-head coordinate of the sampled minimum [m].
    du : float
        Grid step of the sampling [m].

    Returns
    -------
    tuple of float
        Gap [m] and rail-head coordinate u [m] of the minimum.
    """
    lo, hi = u0 - du, u0 + du
    for _ in range(4):
        x = np.linspace(lo, hi, 33)
        g = vertical_gap(pair, x, shift)
        i = min(max(int(np.argmin(g)), 1), 31)
        h = x[1] - x[0]
        lo, hi = x[i] - h, x[i] + h
    x3 = np.array([lo, 0.5 * (lo + hi), hi])
    g3 = vertical_gap(pair, x3, shift)
    xm = x3[1]
    curv = g3[0] - 2.0 * g3[1] + g3[2]
    if np.all(np.isfinite(g3)) and curv > 0.0:
        xm = x3[1] + 0.25 * (hi - lo) * (g3[0] - g3[2]) / curv
        xm = min(max(xm, lo), hi)
    gm = float(vertical_gap(pair, xm, shift))
    if gm > g3[1]:  # the parabola is not a model of a kinked gap: keep the best sample
        xm, gm = x3[1], float(g3[1])
    return gm, float(xm)


def contact_points(pair: TrackPair, shift: float = 0.0, two_point_tol: float = 1e-5, n: int = 4001):
    """All local minima of the gap within ``two_point_tol`` [m] of the global minimum, best first.

    More than one entry means (near) two-point contact, typically tread + flange root.  Minima closer than 1 mm are
    merged; a conformal band (constant gap along an arc, e.g. the S1002 R13 flange root on the 60E1 R13 gauge
    corner) shows up as several points about 1 mm apart.

    Parameters
    ----------
    pair, shift : TrackPair, float
        As in :func:`gap_function`.
    two_point_tol : float, optional
        Gap tolerance above the global minimum within which a local minimum counts as a contact point [m].
    n : int, optional
        Number of samples of the gap over the rail head [1].

    Returns
    -------
    list of ContactPoint
        Best first.
    """
    shift = finite("lateral shift", shift)
    u, g = gap_function(pair, shift, n)
    if not np.any(np.isfinite(g)):
        raise InputError(f"lateral shift {shift!r} m puts the wheel outside the rail head")
    du = u[1] - u[0]
    gmin_grid = float(np.min(g))
    inner = (g[1:-1] <= g[:-2]) & (g[1:-1] <= g[2:]) & np.isfinite(g[1:-1])
    idx = np.nonzero(inner)[0] + 1
    if idx.size == 0:
        idx = np.array([int(np.argmin(g))])
    # only refine candidates that can end within the tolerance (grid error of the gap is far below 1 µm)
    idx = idx[g[idx] <= gmin_grid + two_point_tol + 1e-6]
    idx = idx[np.argsort(g[idx])][:12]
    found = []
    for i in idx:
        found.append(refine_gap_minimum(pair, float(u[i]), float(du), shift))
    gmin = min(f for f, _ in found)
    pts = sorted((f, x) for f, x in found if f <= gmin + two_point_tol)
    merged: list[tuple[float, float]] = []
    for f, x in pts:
        if all(abs(x - x2) > 1e-3 for _, x2 in merged):
            merged.append((f, x))
    return [contact_point_at(pair, x, shift) for _, x in merged]


def contact_point(pair: TrackPair, shift: float = 0.0) -> ContactPoint:
    """The contact point (global minimum of the vertical gap) for lateral wheelset shift ``shift`` [m].

    Parameters
    ----------
    pair, shift : TrackPair, float
        As in :func:`gap_function`.

    Returns
    -------
    ContactPoint
    """
    return contact_points(pair, shift, two_point_tol=0.0)[0]


def contact_geometry_table(pair: TrackPair, shifts) -> dict:
    """Contact geometry of a symmetric wheelset versus lateral displacement ``shifts`` [m] (toward the right).

    For each wheelset displacement y the right-hand pair is shifted by +y toward its field side and the left-hand
    pair (mirror image) by −y.  Returns arrays [SI]: ``y``, ``y_wheel_right``, ``y_wheel_left``,
    ``rolling_radius_right``, ``rolling_radius_left``, ``delta_r`` (= r_right − r_left), ``contact_angle_right``,
    ``contact_angle_left``, ``kappa_wheel_right``, ``kappa_rail_right``, ``kappa_wheel_left``, ``kappa_rail_left``,
    ``n_points_right``, ``n_points_left`` (number of contact points within 10 µm: >1 flags two-point contact).

    Parameters
    ----------
    pair : TrackPair
        Wheel/rail pair from :func:`track_pair`.
    shifts : array_like
        Lateral wheelset displacements, positive toward the right [m].

    Returns
    -------
    dict of numpy.ndarray
        The arrays listed above, SI units (counts for ``n_points_*``).
    """
    ys = np.atleast_1d(np.asarray(shifts, dtype=float))
    keys = ["y_wheel", "rolling_radius", "contact_angle", "kappa_wheel", "kappa_rail", "n_points"]
    out = {f"{k}_{side}": np.empty(ys.size) for k in keys for side in ("right", "left")}
    for i, y in enumerate(ys):
        for side, s in (("right", y), ("left", -y)):
            pts = contact_points(pair, s, two_point_tol=1e-5)
            c = pts[0]
            out[f"y_wheel_{side}"][i] = c.y_wheel
            out[f"rolling_radius_{side}"][i] = c.rolling_radius
            out[f"contact_angle_{side}"][i] = c.contact_angle
            out[f"kappa_wheel_{side}"][i] = c.kappa_wheel
            out[f"kappa_rail_{side}"][i] = c.kappa_rail
            out[f"n_points_{side}"][i] = len(pts)
    out["y"] = ys
    out["delta_r"] = out["rolling_radius_right"] - out["rolling_radius_left"]
    return out


def equivalent_conicity_from_delta_r(y, delta_r, amplitude: float, e0: float, r0: float) -> float:
    """Equivalent conicity tan γe for the wheelset amplitude ``amplitude`` [m] from a tabulated Δr(y).

    Method of EN 15302 Annex B (integration of the nonlinear kinematic equation, then Klingel's formula). The
    kinematic (Klingel) motion y'' = −Δr(y)/(2 e0 r0) along the track (e0 half the distance between the contact
    points, r0 the nominal rolling radius) is a conservative oscillation in the potential S(y) = ∫ Δr dy between the
    turning points y1 < y0 < y2 with S(y1) = S(y2), where y0 is the equilibrium (Δr(y0) = 0, the minimum of S) and
    the amplitude is ŷ = (y2 − y1)/2. Its wavelength is

        λ = 2 √(e0 r0) ∫_{y1}^{y2} dy / √(S(y2) − S(y)),  evaluated with y = c + ŷ sin θ, c = (y1 + y2)/2,

    and tan γe = e0 r0 (2π/λ)², which reproduces Klingel's λ = 2π √(e0 r0 / tan γ) for a cone (Δr = 2 y tan γ). For
    an odd Δr (a symmetric wheelset on a symmetric track) y0 = 0 and y1,2 = ∓ŷ; an asymmetric Δr (e.g. unequal wheel
    diameters) oscillates about its own y0, as EN 15302 prescribes. Where Δr ≡ 0 over the whole excursion there is
    no restoring force, λ → ∞ and tan γe = 0 (the standard tabulates 0 there).
    Validated against the EN 15302 Annex E reference cases (tests/regression/test_en15302_reference.py).

    Parameters
    ----------
    y : array_like
        Lateral wheelset displacements, strictly increasing [m].
    delta_r : array_like
        Rolling-radius difference Δr(y) = r_right − r_left [m].
    amplitude : float
        Wheelset amplitude ŷ [m].
    e0 : float
        Half the distance between the contact points [m].
    r0 : float
        Nominal rolling radius [m].

    Returns
    -------
    float
        tan γe [1].
    """
    from scipy.integrate import cumulative_trapezoid
    from scipy.optimize import brentq

    yv = np.asarray(y, dtype=float)
    dr = np.asarray(delta_r, dtype=float)
    amp = positive("amplitude", amplitude)
    if yv.ndim != 1 or yv.shape != dr.shape or yv.size < 2 or np.any(np.diff(yv) <= 0):
        raise InputError("y must increase strictly and match delta_r in length")
    if 2.0 * amp > yv[-1] - yv[0] + 1e-12:
        raise InputError(f"amplitude {amplitude!r} m exceeds the tabulated lateral displacements")
    S_nodes = cumulative_trapezoid(dr, yv, initial=0.0)
    slope = np.diff(dr) / np.diff(yv)

    def S(x):
        # exact integral of the piecewise-linear Δr from y[0] to x
        k = np.clip(np.searchsorted(yv, x, side="right") - 1, 0, yv.size - 2)
        t = x - yv[k]
        return S_nodes[k] + dr[k] * t + 0.5 * slope[k] * t * t

    def no_oscillation():
        return InputError(f"no kinematic oscillation of amplitude {amplitude!r} m: Δr does not restore the wheelset")

    # equilibrium y0: where Δr rises through zero (the minimum of S), the crossing nearest the table's centre
    rising = (dr[:-1] <= 0.0) & (dr[1:] >= 0.0) & (dr[1:] > dr[:-1])
    if not rising.any():
        if np.all(dr == 0.0):
            return 0.0
        raise no_oscillation()
    ks = np.nonzero(rising)[0]
    lo_y = yv[0]
    k0 = int(ks[np.argmin(np.abs(0.5 * (yv[ks] + yv[ks + 1]) - 0.5 * (lo_y + yv[-1])))])
    y0 = yv[k0] - dr[k0] / slope[k0]
    # a dead band (Δr = 0 on an interval around y0) as wide as the excursion: no restoring force, tan γe = 0
    za = zb = y0
    if dr[k0] == 0.0:
        j = k0
        while j > 0 and dr[j - 1] == 0.0:
            j -= 1
        za, zb = yv[j], yv[k0]
    if 2.0 * amp <= (zb - za) * (1.0 + 1e-9):
        return 0.0

    # turning points: y1 < y0 < y2 with S(y1) = S(y2) and y2 - y1 = 2 amp
    hi = yv[-1]

    def left_partner(y2):
        target = S(y2)
        if S(lo_y) < target:  # the partner lies beyond the table: clamp (rejected below if it is the solution)
            return lo_y
        if S(za) >= target:  # y2 at the bottom of the well (round-off)
            return za
        return brentq(lambda x: S(x) - target, lo_y, za, xtol=1e-15)

    def gap(y2):
        return (y2 - left_partner(y2)) - 2.0 * amp

    y2_hi = min(hi, za + 2.0 * amp)
    if gap(y2_hi) < 0.0:
        raise InputError(f"amplitude {amplitude!r} m exceeds the tabulated lateral displacements")
    y2 = brentq(gap, zb + 1e-15, y2_hi, xtol=1e-15)
    y1 = y2 - 2.0 * amp
    if y1 < lo_y - 1e-12 or abs(S(y1) - S(y2)) > 1e-9 * max(abs(S(y2)), 1e-30) + 1e-18:
        raise InputError(f"amplitude {amplitude!r} m exceeds the tabulated lateral displacements")
    c = 0.5 * (y1 + y2)

    nth = 4000
    th = -0.5 * math.pi + (np.arange(nth) + 0.5) * (math.pi / nth)  # midpoint rule in θ (integrable end points)
    diff = S(np.array(y2)) - S(c + amp * np.sin(th))
    if np.any(diff < 0):
        raise no_oscillation()
    diff = np.maximum(diff, np.finfo(float).tiny)
    integral = float(np.sum(amp * np.cos(th) / np.sqrt(diff)) * (math.pi / nth))
    lam = 2.0 * math.sqrt(e0 * r0) * integral
    return e0 * r0 * (2.0 * math.pi / lam) ** 2


def equivalent_conicity(pair: TrackPair, amplitude: float = 0.003, step: float = 1e-4) -> float:
    """Equivalent conicity (EN 15302 Annex B method) of a symmetric wheelset on ``pair`` at ``amplitude`` [m].

    Parameters
    ----------
    pair : TrackPair
        Wheel/rail pair from :func:`track_pair`.
    amplitude : float, optional
        Wheelset amplitude ŷ [m].
    step : float, optional
        Step of the lateral displacement grid of Δr(y) [m].

    Returns
    -------
    float
        tan γe [1].
    """
    amp = positive("amplitude", amplitude)
    ys = np.arange(0.0, amp + step * 1.5, step)
    r_right = np.array([contact_point(pair, y).rolling_radius for y in ys])
    r_left = np.array([contact_point(pair, -y).rolling_radius for y in ys])
    y_full = np.concatenate([-ys[:0:-1], ys])
    dr_half = r_right - r_left
    dr_full = np.concatenate([-dr_half[:0:-1], dr_half])
    e0 = contact_point(pair, 0.0).Y
    return equivalent_conicity_from_delta_r(y_full, dr_full, amp, e0, pair.wheel_radius)
