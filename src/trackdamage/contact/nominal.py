"""Nominal wheel–rail contact of a centred wheelset: geometry + Hertz + Kalker coefficients in one call.

The engine's per-wheel constants: contact point of the S1002 tread on the inclined rail head of a centred wheelset
(geometry conventions in :mod:`trackdamage.contact.geometry`), the combined curvatures, the Hertz ellipse and
constant (:mod:`trackdamage.contact.hertz`), and Kalker's coefficients (:mod:`trackdamage.contact.kalker`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass

import numpy as np

from ..errors import InputError
from ..profiles.builtin import _S_A_B, _S_B_C, _rail_entry, _wheel_entry, rail_head_limits
from ..validation import positive
from .geometry import contact_point, track_pair
from .hertz import hertz_contact, shear_modulus
from .kalker import kalker_c33, kalker_coefficients

__all__ = ["ContactParameters", "contact_resonance_hz", "hertz_tangent_stiffness", "nominal_contact_parameters",
           "NominalContact", "nominal_contact", "check_wheel_radius", "check_wheel_load", "check_running_contact",
           "WHEEL_RADIUS_RANGE", "MAX_WHEEL_LOAD", "TREAD_ZONES"]

#: nominal wheel radius accepted (m): EN 13715 tread profiles serve wheels of 330 mm up to 1250 mm diameter
#: (Table A1's wheel is 1250 mm); 0.65 m leaves room for a new, slightly larger wheel
WHEEL_RADIUS_RANGE = (0.165, 0.65)
#: largest static wheel load accepted (N): 2.5 times the wheel load of the heaviest heavy-haul axle in service
#: (40 t per axle, 196 kN per wheel); the flat's impact loads arise inside the engine, not from this input
MAX_WHEEL_LOAD = 5.0e5
#: tread of each built-in wheel profile (m from the tape circle, + toward the field side): S1002 section B of
#: EN 13715 (between the flange root, section C, and the field-side chamfer, section A)
TREAD_ZONES = {"S1002": (_S_B_C * 1e-3, _S_A_B * 1e-3)}


@dataclass(frozen=True)
class NominalContact:
    """Nominal contact of one wheel of a centred wheelset (SI units).

    ``A``, ``B`` [1/m] are the Hertz gap coefficients h = A x² + B y² (half the sums of the principal curvatures):
    A = ½ cos γ / r (rolling direction, straight rail), B = ½ (κ_rail + κ_wheel) (lateral; κ_wheel < 0 on the
    hollow S1002 tread).  ``a`` (rolling) and ``b`` (lateral) are the semi-axes, ``C_H`` = N/δ^1.5, ``delta`` the
    approach at ``load``, ``p0`` the maximum pressure, ``G`` the shear modulus; C11…C33 Kalker's coefficients at
    a/b (C33 is NaN outside Kalker's table, see :func:`~trackdamage.contact.kalker.kalker_c33`).
    """

    rolling_radius: float
    contact_angle: float
    A: float
    B: float
    a: float
    b: float
    C_H: float
    p0: float
    delta: float
    C11: float
    C22: float
    C23: float
    C33: float
    G: float
    load: float
    kappa_wheel: float
    kappa_rail: float
    y_wheel: float

    def as_dict(self) -> dict:
        """Plain dict of the fields (for JSON)."""
        return asdict(self)


def nominal_contact(wheel: str = "S1002", rail: str = "60E2", inclination: float = 1 / 40, gauge: float = 1.435,
                    wheel_radius: float = 0.625, load: float = 1.0e5, E: float = 2.1e11, nu: float = 0.28,
                    flange_back_spacing: float = 1.360) -> NominalContact:
    """Nominal contact of a centred wheelset's wheel on its rail (lengths in m, load in N, E in Pa).

    Geometry: minimum vertical gap of the built-in profiles with the rail inclined by ``inclination`` and placed by
    ``gauge`` (14 mm below the top), wheel tape circle 70 mm outside the flange back, flange backs
    ``flange_back_spacing`` apart.  Hertz: Johnson (1985) §4.2.  Kalker: Table E.3 (CONTACT linrol interpolation).

    Parameters
    ----------
    wheel, rail, inclination, gauge, wheel_radius, flange_back_spacing : str, str, float, float, float, float
        As in :func:`trackdamage.contact.geometry.track_pair` (units there).
    load : float, optional
        Static wheel load [N].
    E, nu : float, optional
        As in :func:`trackdamage.contact.hertz.hertz_contact` (units there).

    Returns
    -------
    NominalContact
        Contact point, Hertz ellipse and Kalker coefficients (SI units).
    """
    load = check_wheel_load(load)
    check_wheel_radius(wheel_radius)
    pair = track_pair(wheel, rail, inclination, gauge, flange_back_spacing, wheel_radius)
    cp = check_running_contact(pair)
    A = 0.5 * cp.kappa_wheel_rolling
    B = 0.5 * (cp.kappa_wheel + cp.kappa_rail)
    h = hertz_contact(A, B, load, E, nu)
    head = 2.0 * rail_head_limits(pair.rail)
    if 2.0 * h.b > head or 2.0 * h.a > head:
        raise InputError(f"load {load / 1e3:.4g} kN gives a Hertz contact ellipse of {2e3 * h.a:.3g} x "
                         f"{2e3 * h.b:.3g} mm, wider than the {head * 1e3:.0f} mm head of rail {pair.rail}: "
                         "not a wheel load")
    c11, c22, c23 = kalker_coefficients(h.a / h.b, nu)
    c33 = kalker_c33(h.a / h.b, nu)
    return NominalContact(
        rolling_radius=cp.rolling_radius, contact_angle=cp.contact_angle, A=A, B=B, a=h.a, b=h.b, C_H=h.C_H,
        p0=h.p0, delta=h.delta, C11=c11, C22=c22, C23=c23, C33=c33, G=shear_modulus(E, nu), load=load,
        kappa_wheel=cp.kappa_wheel, kappa_rail=cp.kappa_rail, y_wheel=cp.y_wheel,
    )


def check_wheel_radius(wheel_radius: float) -> float:
    """The nominal wheel radius (m) if it lies in :data:`WHEEL_RADIUS_RANGE`, else InputError with the range.

    Parameters
    ----------
    wheel_radius : float
        Nominal wheel radius [m].

    Returns
    -------
    float
        The radius [m].
    """
    r = positive("wheel radius", wheel_radius)
    lo, hi = WHEEL_RADIUS_RANGE
    if not lo <= r <= hi:
        raise InputError(f"wheel radius {r * 1e3:.4g} mm is outside {lo * 1e3:.0f}-{hi * 1e3:.0f} mm (wheel "
                         "diameters 330-1300 mm; EN 13715 profiles serve 330-1250 mm)")
    return r


def check_wheel_load(load: float) -> float:
    """The static wheel load (N) if it is > 0 and at most :data:`MAX_WHEEL_LOAD`, else InputError with the range.

    Parameters
    ----------
    load : float
        Static wheel load [N].

    Returns
    -------
    float
        The load [N].
    """
    q = positive("load", load)
    if q > MAX_WHEEL_LOAD:
        raise InputError(f"wheel load {q / 1e3:.4g} kN is beyond any railway wheel: the range is 0-"
                         f"{MAX_WHEEL_LOAD / 1e3:.0f} kN (2.5 x the 196 kN wheel of a 40 t heavy-haul axle)")
    return q


def check_running_contact(pair):
    """The centred wheelset's contact point if it lies on the tread of the wheel profile (:data:`TREAD_ZONES`),
    else InputError: the gauge and flange-back spacing put the running contact on the flange or off the tread.
    The message gives the range of gauge - flange back spacing that the profiles allow at this flange back.

    Parameters
    ----------
    pair : TrackPair
        Wheel/rail pair from :func:`trackdamage.contact.geometry.track_pair`.

    Returns
    -------
    ContactPoint
        The contact point of the centred wheelset.
    """
    cp = contact_point(pair, 0.0)
    lo, hi = TREAD_ZONES[pair.wheel]
    if lo <= cp.y_wheel <= hi:
        return cp
    where = "on the flange" if cp.y_wheel < lo else "off the tread (field-side chamfer)"
    d = pair.gauge - pair.flange_back_spacing
    rng = allowed_gauge_clearance(pair.wheel, pair.rail, pair.inclination, pair.flange_back_spacing, pair.wheel_radius)
    allowed = ("no gauge puts it on the tread" if rng is None else
               f"the profiles allow {rng[0] * 1e3:.0f}-{rng[1] * 1e3:.0f} mm, i.e. a gauge of "
               f"{(pair.flange_back_spacing + rng[0]) * 1e3:.0f}-{(pair.flange_back_spacing + rng[1]) * 1e3:.0f} mm "
               f"at this flange back spacing")
    raise InputError(f"gauge {pair.gauge * 1e3:.6g} mm with flange back spacing {pair.flange_back_spacing * 1e3:.6g} mm "
                     f"(difference {d * 1e3:.4g} mm) puts the running contact of the centred wheelset {where}, "
                     f"{cp.y_wheel * 1e3:.1f} mm from the tape circle (tread {lo * 1e3:.1f} to {hi * 1e3:.1f} mm); "
                     f"{allowed}")


@functools.lru_cache(maxsize=32)
def allowed_gauge_clearance(wheel: str, rail: str, inclination: float, flange_back_spacing: float,
                            wheel_radius: float) -> tuple[float, float] | None:
    """Range (m) of gauge - flange back spacing whose centred contact lies on the tread (scan in 0.5 mm steps from
    10 to 200 mm; the outermost on-tread values), or None."""
    _wheel_entry(wheel), _rail_entry(rail)
    lo, hi = TREAD_ZONES[wheel.upper()]
    ok = []
    for d in np.arange(0.010, 0.2001, 0.0005):
        try:
            cp = contact_point(track_pair(wheel, rail, inclination, flange_back_spacing + d, flange_back_spacing,
                                          wheel_radius), 0.0)
        except InputError:
            continue
        if lo <= cp.y_wheel <= hi:
            ok.append(float(d))
    return (min(ok), max(ok)) if ok else None


@dataclass
class ContactParameters:
    """Nominal contact of the S1002 wheel on the 60E2 rail (or the profiles of the track set) at the static load."""

    C_H: float
    a0: float
    b0: float
    N0: float
    G: float
    C11: float
    C22: float
    C23: float
    rolling_radius: float


def nominal_contact_parameters(track: dict, wheel_radius: float, gauge: float, static_load: float) -> ContactParameters:
    """C_H, ellipse and Kalker coefficients from :func:`trackdamage.contact.nominal_contact` at ``static_load``.

    Parameters
    ----------
    track : dict
        Track parameter tree; its ``"contact"`` entry gives ``wheel_profile``, ``rail_profile``, ``inclination`` [1],
        ``young_modulus`` [Pa] and ``poisson_ratio`` [1].
    wheel_radius : float
        Nominal wheel rolling radius [m].
    gauge : float
        Track gauge [m].
    static_load : float
        Static wheel load [N].

    Returns
    -------
    ContactParameters
        Hertz constant [N/m^1.5], semi-axes [m], load [N], shear modulus [Pa], Kalker coefficients [1] and rolling
        radius [m].
    """
    c = track["contact"]
    nc = nominal_contact(wheel=c["wheel_profile"], rail=c["rail_profile"], inclination=c["inclination"], gauge=gauge,
                         wheel_radius=wheel_radius, load=static_load, E=c["young_modulus"], nu=c["poisson_ratio"])
    return ContactParameters(C_H=float(nc.C_H), a0=float(nc.a), b0=float(nc.b), N0=float(static_load), G=float(nc.G),
                             C11=float(nc.C11), C22=float(nc.C22), C23=float(nc.C23),
                             rolling_radius=float(nc.rolling_radius))


def hertz_tangent_stiffness(C_H: float, N: float) -> float:
    """Linearised Hertz stiffness dN/d delta = 1.5 C_H^(2/3) N^(1/3) (N/m) at load N (from N = C_H delta^1.5).

    Parameters
    ----------
    C_H : float
        Hertz constant [N/m^1.5].
    N : float
        Normal load [N].

    Returns
    -------
    float
        Tangent stiffness dN/dδ [N/m].
    """
    return 1.5 * C_H ** (2.0 / 3.0) * N ** (1.0 / 3.0)


def contact_resonance_hz(k_H: float, m_wheel: float, m_rail: float) -> float:
    """Wheel-on-rail contact resonance (Hz), wheel and rail masses on the Hertz spring (Knothe & Grassie,
    Vehicle System Dynamics 22, 1993):
    f = (1/2pi) sqrt(k_H (1/m_w + 1/m_r)).

    Parameters
    ----------
    k_H : float
        Linearised Hertz contact stiffness [N/m].
    m_wheel : float
        Wheel (unsprung) mass on the spring [kg].
    m_rail : float
        Effective rail mass on the spring [kg].

    Returns
    -------
    float
        Resonance frequency [Hz].
    """
    return math.sqrt(k_H * (1.0 / m_wheel + 1.0 / m_rail)) / (2.0 * math.pi)
