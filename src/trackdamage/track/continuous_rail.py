"""Lumped lateral and roll support of the moving track, derived from the continuous rail on discrete rail seats.

The moving track (one rail body per wheel) must carry the stiffness a *continuous* rail presents to a wheel, which
spreads the wheel's force over several rail seats; the bare stiffness of one fastening assembly is several times
too soft and, with Table A1's lateral fastener value, lets 40 kN of lateral force move the rail head by centimetres.

Two classical results for an infinite beam on a continuous (Winkler) foundation, the rail seats of stiffness k_s at
spacing a smeared to a foundation modulus k = k_s / a (within 2 % of discrete seats while beta a <= 1, checked in the tests; Timoshenko, *Method of analysis
of statical and dynamical stresses in rail*, 1927; Esveld, *Modern Railway Track*, 2nd ed. 2001, Sec. 5.2):

* **bending** (Hetényi, *Beams on Elastic Foundation*, 1946, Sec. 3): a point force F deflects the beam under it by
  w = F beta / (2 k), beta = (k / (4 EI))^(1/4); the point stiffness is K = 2 k / beta = 8 EI beta^3;
* **torsion** (GJ phi'' = k_t phi, a rod on a torsional foundation): smeared, K_t = 2 sqrt(GJ k_t) (Hetényi's
  string on an elastic foundation). But the rail's torsional length sqrt(GJ a / k_s) (0.46 m for a 60 kg/m rail on
  the pad below) is shorter than a sleeper bay, so smearing overestimates it by ~16 %; the engine therefore uses the
  exact result for discrete seats with the moment applied above a seat, from the lattice recurrence
  phi_n = r^|n|, r + 1/r = 2 + k_s a / GJ:  K_t = k_s + 2 (GJ / a) (1 - r)  (:func:`discrete_torsion_point_stiffness`).
  Saint-Venant torsion only: the rail's warping stiffness adds little (its characteristic length
  sqrt(E C_w / G J) is about 0.14 m for a 60 kg/m rail, a quarter of a sleeper bay).

K / k_s is the number of rail seats that effectively carry the wheel ("effective support count"); the lumped
damping of the same seats is that count times the seat's damping.

Which motion each lumped element carries (module :mod:`trackdamage.track.moving_track`):

* the lateral **fastener** (rail -> sleeper): the rail bending laterally on the fastenings of a fixed track panel
  (the gauge-spreading mode: the two rails move apart, the sleepers, rigid in gauge, do not), EI = E I_z of one rail;
* the lateral **ballast** element (sleeper -> ground, per rail seat): the whole panel (two rails, sleepers rigidly
  fastened) shifting on the ballast, EI = 2 E I_z, k = 2 k_b / a; the panel's frame action is neglected
  (conservative, softer);
* the rail **roll** (the pad's roll stiffness k_fz b^2 / 12 per seat, :mod:`moving_track`): torsion of one rail.
"""

from __future__ import annotations

import math

from ..errors import InputError
from ..validation import positive

#: largest beta a for which the smeared rail is used (discrete seats: within 2 % up to beta a = 1, +5 % / -8 % above a
#: seat / mid-bay at 1.4; tests/unit/test_continuous_rail.py)
MAX_BETA_SPACING = 1.4


def winkler_beta(bending_stiffness: float, foundation_modulus: float) -> float:
    """beta = (k / (4 EI))^(1/4), 1/m: the inverse characteristic length of a beam on a Winkler foundation
    (Hetényi 1946). ``bending_stiffness`` EI in N m^2, ``foundation_modulus`` k in N/m^2.

    Parameters
    ----------
    bending_stiffness : float
        Bending stiffness EI of the beam [N m²].
    foundation_modulus : float
        Winkler foundation modulus k [N/m²].

    Returns
    -------
    float
        β [1/m].
    """
    EI = positive("bending stiffness EI (N m^2)", bending_stiffness)
    k = positive("foundation modulus k (N/m^2)", foundation_modulus)
    return (k / (4.0 * EI)) ** 0.25


def beam_point_stiffness(bending_stiffness: float, foundation_modulus: float) -> float:
    """Static point stiffness K = 2 k / beta (N/m) of an infinite Euler-Bernoulli beam on a Winkler foundation
    under a point force (Hetényi 1946; Esveld 2001, Sec. 5.2).

    Parameters
    ----------
    bending_stiffness, foundation_modulus : float
        As in :func:`winkler_beta`.

    Returns
    -------
    float
        K [N/m].
    """
    k = positive("foundation modulus k (N/m^2)", foundation_modulus)
    return 2.0 * k / winkler_beta(bending_stiffness, k)


def torsion_point_stiffness(torsional_rigidity: float, foundation_modulus: float) -> float:
    """Static point roll stiffness K_t = 2 sqrt(GJ k_t) (N m/rad) of an infinite rod on a torsional Winkler
    foundation k_t (N m/rad per m) under a point moment (Saint-Venant torsion; Hetényi 1946, string analogue).

    Parameters
    ----------
    torsional_rigidity : float
        Torsional rigidity GJ of the rod [N m²].
    foundation_modulus : float
        Torsional foundation modulus k_t [N m/rad per m].

    Returns
    -------
    float
        K_t [N m/rad].
    """
    GJ = positive("torsional rigidity GJ (N m^2)", torsional_rigidity)
    kt = positive("torsional foundation modulus k_t (N m/rad/m)", foundation_modulus)
    return 2.0 * math.sqrt(GJ * kt)


def discrete_torsion_point_stiffness(torsional_rigidity: float, seat_stiffness: float, spacing: float) -> float:
    """Exact roll stiffness (N m/rad) of an infinite rod of rigidity GJ on discrete roll springs k_s at spacing a,
    for a moment above a seat: K = k_s + 2 (GJ/a)(1 - r), r + 1/r = 2 + k_s a / GJ (module docstring).

    Parameters
    ----------
    torsional_rigidity : float
        Torsional rigidity GJ of the rod [N m²].
    seat_stiffness : float
        Roll stiffness k_s of one discrete support [N m/rad].
    spacing : float
        Support spacing a [m].

    Returns
    -------
    float
        K [N m/rad].
    """
    GJ = positive("torsional rigidity GJ (N m^2)", torsional_rigidity)
    ks = positive("seat roll stiffness k_s (N m/rad)", seat_stiffness)
    a = positive("seat spacing a (m)", spacing)
    c = 2.0 + ks * a / GJ
    r = 0.5 * (c - math.sqrt(c * c - 4.0))
    return ks + 2.0 * GJ / a * (1.0 - r)


def effective_support_count(point_stiffness: float, seat_stiffness: float) -> float:
    """Number of rail seats that effectively carry a point load: K / k_s.

    Parameters
    ----------
    point_stiffness : float
        Point stiffness K of the continuous model (N/m, or N m/rad for roll).
    seat_stiffness : float
        Stiffness k_s of one rail seat, same unit as ``point_stiffness``.

    Returns
    -------
    float
        K / k_s [1].
    """
    return positive("point stiffness", point_stiffness) / positive("seat stiffness", seat_stiffness)


def lumped_track_support(p: dict) -> dict:
    """Lumped lateral and roll elements of the moving track from the per-rail-seat values of track set ``p``.

    Returns a dict (SI) with ``fastener_y`` / ``fastener_cy`` (lateral fastener per rail: stiffness, damping),
    ``ballast_y`` / ``ballast_cy`` (lateral ballast per rail seat of the lumped sleeper), ``rail_roll`` (lumped
    rail-roll stiffness, N m/rad) and the effective support counts ``n_fastener``, ``n_ballast``, ``n_roll`` and
    ``beta_fastener`` (1/m). ``p["continuous_rail"]`` holds the rail section and the sleeper spacing; without it
    (an older parameter set) the seat values are used as the lumped ones (counts 1).

    Parameters
    ----------
    p : dict
        Validated track parameter set (SI values: N/m, N s/m, kg, m).

    Returns
    -------
    dict
    """
    fa, ba = p["fastener"], p["ballast"]
    seat_roll = fa["stiffness_z"] * fa["pad_width"] ** 2 / 12.0
    cr = p.get("continuous_rail")
    if cr is None:
        return {"fastener_y": fa["stiffness_y"], "fastener_cy": fa["damping_y"], "ballast_y": ba["stiffness_y"],
                "ballast_cy": ba["damping_y"], "rail_roll": seat_roll, "n_fastener": 1.0, "n_ballast": 1.0,
                "n_roll": 1.0, "beta_fastener": math.nan}
    a = positive("continuous_rail.sleeper_spacing (m)", cr["sleeper_spacing"])
    E = float(p["contact"]["young_modulus"])
    EIz = E * float(cr["rail_inertia_z"])
    GJ = float(cr["shear_modulus"]) * float(cr["rail_torsion_constant"])
    beta_a = winkler_beta(EIz, fa["stiffness_y"] / a) * a
    if beta_a > MAX_BETA_SPACING:
        raise InputError("continuous_rail: the lateral fastener is too stiff for a smeared (Winkler) foundation "
                         f"at sleeper spacing {a:g} m (beta a = {beta_a:.2f} > {MAX_BETA_SPACING})")
    K_f = beam_point_stiffness(EIz, fa["stiffness_y"] / a)
    K_b = 0.5 * beam_point_stiffness(2.0 * EIz, 2.0 * ba["stiffness_y"] / a)
    K_r = discrete_torsion_point_stiffness(GJ, seat_roll, a)
    n_f = effective_support_count(K_f, fa["stiffness_y"])
    n_b = effective_support_count(K_b, ba["stiffness_y"])
    return {"fastener_y": K_f, "fastener_cy": n_f * fa["damping_y"], "ballast_y": K_b,
            "ballast_cy": n_b * ba["damping_y"], "rail_roll": K_r, "n_fastener": n_f, "n_ballast": n_b,
            "n_roll": effective_support_count(K_r, seat_roll), "beta_fastener": winkler_beta(EIz, fa["stiffness_y"] / a)}


__all__ = ["winkler_beta", "beam_point_stiffness", "torsion_point_stiffness", "discrete_torsion_point_stiffness", "effective_support_count",
           "lumped_track_support"]
