"""Jenkins et al. (1974) P1 / P2 forces for a dipped joint, and the equivalent dip angle of a wheel flat.

Source: Jenkins, Stephenson, Clayton, Morland & Lyon, "The effect of track and vehicle parameters on wheel/rail
vertical dynamic forces", *Railway Engineering Journal* 3(1), 1974.
UK standard values for the P2 check (Railway Group Standard GM/TT0088): k_t = 150 MN/m, c_t = 87 kNs/m,
m_t = 245 kg, 2α = 0.02 rad, P2 limit 322 kN.

P2 is the low-frequency force: the unsprung mass and the track mass oscillating together on the track stiffness after
a sudden change 2αV of the vertical velocity at the contact. For flats Jenkins' formulas are only a low-speed bound
(the formulas are linear and assume continuous contact, which a flat breaks at higher speeds: Newton & Clark,
J. Mech. Eng. Sci. 21, 1979).
"""

from __future__ import annotations

import math

from ..errors import InputError
from ..validation import non_negative, positive
from .flat import _check, _shape

#: GM/TT0088 track parameters for the P2 check (per rail): stiffness N/m, damping N·s/m, mass kg, dip angle rad.
GMTT0088_TRACK_STIFFNESS = 150.0e6
GMTT0088_TRACK_DAMPING = 87.0e3
GMTT0088_TRACK_MASS = 245.0
GMTT0088_DIP_ANGLE = 0.02
GMTT0088_P2_LIMIT = 322.0e3


def jenkins_p1(
    static_load: float,
    dip_angle: float,
    speed: float,
    hertz_stiffness: float,
    effective_rail_mass: float,
    unsprung_mass: float,
) -> float:
    """P1 = P0 + 2α V sqrt(k_H m_e / (1 + m_e/m_u)) (N); Jenkins et al. (1974).

    ``static_load`` P0 (N), ``dip_angle`` total 2α (rad), ``speed`` V (m/s), ``hertz_stiffness`` linearised k_H
    (N/m), ``effective_rail_mass`` m_e (kg), ``unsprung_mass`` m_u per wheel (kg).

    Parameters
    ----------
    static_load : float
        Static wheel load P0 [N].
    dip_angle : float
        Total dip angle 2α [rad].
    speed : float
        Vehicle speed V [m/s].
    hertz_stiffness : float
        Linearised Hertz contact stiffness k_H [N/m].
    effective_rail_mass : float
        Effective rail mass m_e [kg].
    unsprung_mass : float
        Unsprung mass per wheel m_u [kg].

    Returns
    -------
    float
        P1 [N].
    """
    p0 = non_negative("static_load", static_load)
    a2 = non_negative("dip_angle", dip_angle)
    v = non_negative("speed", speed)
    kh = positive("hertz_stiffness", hertz_stiffness)
    me = positive("effective_rail_mass", effective_rail_mass)
    mu = positive("unsprung_mass", unsprung_mass)
    return p0 + a2 * v * math.sqrt(kh * me / (1.0 + me / mu))


def jenkins_p2(
    static_load: float,
    dip_angle: float,
    speed: float,
    unsprung_mass: float,
    track_stiffness: float = GMTT0088_TRACK_STIFFNESS,
    track_damping: float = GMTT0088_TRACK_DAMPING,
    track_mass: float = GMTT0088_TRACK_MASS,
) -> float:
    """P2 = P0 + 2α V sqrt(m_u/(m_u+m_t)) [1 − c_t π / (4 sqrt(k_t (m_u+m_t)))] sqrt(k_t m_u) (N); Jenkins (1974).

    ``static_load`` P0 (N), ``dip_angle`` total 2α (rad), ``speed`` V (m/s), ``unsprung_mass`` m_u per wheel (kg),
    track stiffness k_t (N/m), damping c_t (N·s/m), mass m_t (kg) per rail; defaults are GM/TT0088's.
    The bracket is 1 − (π/2) ζ with ζ = c_t / (2 sqrt(k_t (m_u+m_t))), the first-order damping reduction of the
    peak; it is rejected when it would be <= 0 (ζ >= 2/π), outside the formula's validity.

    Parameters
    ----------
    static_load, dip_angle, speed, unsprung_mass : float
        As in :func:`jenkins_p1` (units there).
    track_stiffness : float, optional
        Equivalent track stiffness per rail k_t [N/m].
    track_damping : float, optional
        Equivalent track damping per rail c_t [N s/m].
    track_mass : float, optional
        Equivalent track mass per rail m_t [kg].

    Returns
    -------
    float
        P2 [N].
    """
    p0 = non_negative("static_load", static_load)
    a2 = non_negative("dip_angle", dip_angle)
    v = non_negative("speed", speed)
    mu = positive("unsprung_mass", unsprung_mass)
    kt = positive("track_stiffness", track_stiffness)
    ct = non_negative("track_damping", track_damping)
    mt = non_negative("track_mass", track_mass)
    m = mu + mt
    bracket = 1.0 - ct * math.pi / (4.0 * math.sqrt(kt * m))
    if bracket <= 0.0:
        raise InputError(
            f"track_damping {track_damping!r} N·s/m is too large for Jenkins' P2 formula (damping factor {bracket:.3g})"
        )
    return p0 + a2 * v * math.sqrt(mu / m) * bracket * math.sqrt(kt * mu)


def equivalent_dip_angle(length: float, wheel_radius: float, shape: str = "haversine") -> float:
    """Total equivalent dip angle 2α_eq (rad) of a wheel flat, for use in Jenkins' formulas (Jenkins et al. 1974).

    Haversine: the steepest slope of Δr is π d / L with d = L²/(16R); the wheel meets a slope change of twice that,
    2α_eq = π L / (8R). Chord: the centre path kinks by 2 sin θ0 = L/R at the flat's middle, 2α_eq = L/R.

    Parameters
    ----------
    length, wheel_radius, shape : float, float, str
        As in :func:`trackdamage.defects.flat.flat_depth` (units there).

    Returns
    -------
    float
        2α_eq [rad].
    """
    ell, r = _check(length, wheel_radius)
    return math.pi * ell / (8.0 * r) if _shape(shape) == "haversine" else ell / r
