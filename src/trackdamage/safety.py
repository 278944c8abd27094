"""Running safety: the flange-climbing limit of Nadal, and the EN 14363 limits of the run summary.

EN 14363:2016, *Railway applications - Testing and simulation for the acceptance of running characteristics of
railway vehicles*, 7.6 (limit values): the track shift force (sum Y)_2m against Prud'homme's limit
alpha (10 + P0/3) kN, P0 the static axle load in kN, alpha = 1 for ballasted track of good condition (Prud'homme
1970), and the wheel's (Y/Q)_2m against 0.8 on curves of radius >= 250 m and straight track; both are 2 m sliding
means of the 20 Hz low-passed signals (:mod:`trackdamage.damage.quasistatic`).

Nadal's limit (M.J. Nadal, *Locomotives à vapeur*, Encyclopédie scientifique, Bibliothèque de mécanique appliquée
et génie 186, Paris 1908; the background of the Y/Q derailment criterion of UIC 518 and EN 14363) is the ratio of
the lateral force Y of a wheel on its rail to its vertical force Q at which a wheel in one-point flange contact,
with the contact angle δ and the friction force fully saturated (T = μ N, acting on the wheel up the flange,
the case of a positive angle of attack), is in equilibrium::

    Q = N cos δ + T sin δ,   Y = N sin δ − T cos δ   =>   Y/Q = (tan δ − μ) / (1 + μ tan δ)

A larger Y/Q lifts the wheel up its flange. The limit is accurate for large angles of attack, where the lateral
creep at the flange is saturated; at small angles of attack the longitudinal creep shares the friction and the
wheel climbs at higher Y/Q (Marquis & Greif, *Application of Nadal limit in the prediction of wheel climb
derailment*, ASME/ASCE/IEEE Joint Rail Conference JRC2011-56064, 2011).

The steepest flange contact angle of a wheel/rail pair comes from its contact table: :func:`max_flange_angle`.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import InputError
from .validation import positive

__all__ = ["nadal_limit", "max_flange_angle", "prudhomme_limit", "Y_OVER_Q_LIMIT"]

#: EN 14363 limit of the wheel's (Y/Q)_2m (R >= 250 m and straight track)
Y_OVER_Q_LIMIT = 0.8


def prudhomme_limit(static_axle_load: float, alpha: float = 1.0) -> float:
    """Prud'homme's track shift force limit (sum Y)_lim = alpha (10 kN + P0 / 3), in N for ``static_axle_load`` P0
    in N (EN 14363:2016, 7.6; alpha = 1 for track of good condition).

    Parameters
    ----------
    static_axle_load : float
        Static axle load P0 [N].
    alpha : float, optional
        Prud'homme's factor α [1] (1 for ballasted track of good condition).

    Returns
    -------
    float
        (ΣY)_lim [N].
    """
    P0 = positive("static axle load (N)", static_axle_load)
    return positive("alpha", alpha) * (10.0e3 + P0 / 3.0)


def nadal_limit(flange_angle_rad: float, mu: float) -> float:
    """Nadal's flange-climbing limit Y/Q = (tan δ − μ)/(1 + μ tan δ) (Nadal 1908; module docstring) for the flange
    contact angle δ (rad, in (0, π/2)) and the friction coefficient μ (>= 0). Negative when μ > tan δ (the wheel
    cannot climb such a shallow flange by friction alone: any lateral force pulls it down).

    Parameters
    ----------
    flange_angle_rad : float
        Flange contact angle δ [rad], in (0, π/2).
    mu : float
        Coefficient of friction μ [1], >= 0.

    Returns
    -------
    float
        Y/Q limit [1].
    """
    try:
        delta = float(flange_angle_rad)
        m = float(mu)
    except (TypeError, ValueError):
        raise InputError(f"flange angle and friction coefficient must be numbers, got {flange_angle_rad!r}, "
                         f"{mu!r}") from None
    if not (0.0 < delta < 0.5 * math.pi):
        raise InputError(f"flange angle must be in (0, pi/2) rad, got {flange_angle_rad!r}")
    if not (math.isfinite(m) and m >= 0.0):
        raise InputError(f"friction coefficient must be finite and >= 0, got {mu!r}")
    t = math.tan(delta)
    return (t - m) / (1.0 + m * t)


def max_flange_angle(table) -> float:
    """Steepest contact angle (rad) of the flange zone of a :class:`trackdamage.contact.tables.ContactTable` over
    the lateral shifts where the flange is in contact (unrolled plane ψ = 0, relative to the track plane): the δ of Nadal's
    limit for that wheel/rail pair (S1002 on 60E2 1:40: 70.0°, the flank angle of the S1002 flange, EN 13715).

    Parameters
    ----------
    table : ContactTable
        Contact table of the wheel/rail pair.

    Returns
    -------
    float
        Steepest flange contact angle [rad].
    """
    from .contact.tables import GAMMA, LIFT, NO_CONTACT_LIFT

    flange = table.unrolled[1]
    contact = flange[LIFT] != NO_CONTACT_LIFT
    if not contact.any():
        raise InputError(f"the contact table ({table.description}) has no flange contact")
    return float(np.max(flange[GAMMA][contact]))
