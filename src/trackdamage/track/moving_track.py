"""The moving track of Ye et al. (2021), Fig. 4 / Table A1 (SIMPACK-style; Chaar & Berg, Vehicle System Dynamics 44 suppl., 2006).

Under each wheelset ``i`` and travelling with it: rails ``rail{i}L`` and ``rail{i}R`` (vertical z; lateral y and roll
are added by the lateral model) at y = +-rail.lateral_position, one sleeper ``sleeper{i}`` (z, roll) and the ground.
Force elements: one fastener per rail (rail -> sleeper, k_fz, c_fz) and one ballast element per rail seat
(sleeper -> ground, k_bz, c_bz), all vertical. The track irregularity enters at the contact, as a rail-top geometry
seen by the wheel at its position along the track (not as a motion of the rail bodies).

Lateral model (``lateral=True``, engine II): each rail also gets ``y`` and ``roll`` and each sleeper ``y`` (the rail
and sleeper bodies of SIMPACK's moving track have lateral, vertical and roll DOFs, Chaar & Berg 2006). The rail's
DOFs are those of its CoG, ``rail.cg_depth`` below the crown; the rail stands inclined by the track's inclination
(rotated about its crown toward the track centre), so its CoG and foot lie toward the field side of the crown by
depth x sin(alpha). Elements per rail: a lateral fastener (rail foot centre -> sleeper) and the vertical
fastener split into two halves (k_fz/2, c_fz/2) at the rail foot, +-e either side of its centre; a lateral ballast
element per rail seat (sleeper -> ground, at the sleeper CoG). The lateral elements and the rail's roll stiffness
k_fz e^2 are the LUMPED values that the continuous rail presents to a wheel, derived from the per-rail-seat values
(lateral fastener k_fy, ballast k_by, the pad's roll stiffness k_fz b^2/12 of a uniform pad under a foot of width b)
by :func:`trackdamage.track.continuous_rail.lumped_track_support`; a parameter set without ``[continuous_rail]``
uses the seat values as they are (e = b/(2 sqrt 3)). Rail roll is driven by the contact force's moment about the rail CoG
(:mod:`trackdamage.solver.variants.full`). Use :func:`rail_crown_offset` for the crown's position relative to the
CoG.

The vertical point stiffness per rail is ``k_fz k_bz / (k_fz + k_bz)`` (59 MN/m with Table A1), see
:func:`rail_point_stiffness`.
"""

from __future__ import annotations

import math

from ..solver.system import Body, ForceElement

SLEEPER_CG_DEPTH = 0.20  # m below rail top (CHOICE: 172 mm rail + pad + half a 0.2 m sleeper, rounded)
RAIL_HEIGHT = 0.172  # m, 60E1/60E2 rail height (EN 13674-1): level of the rail foot, where the fastener acts


def rail_crown_offset(p: dict) -> tuple[float, float]:
    """Rail crown relative to the rail's CoG in the pair frame (m; toward the field side, up): the rail stands
    rotated by alpha = atan(inclination) about its crown toward the track centre, CoG ``rail.cg_depth`` below it.

    Parameters
    ----------
    p : dict
        Validated track parameter set (SI values: N/m, N s/m, kg, m).

    Returns
    -------
    tuple of float
        Lateral and vertical offset of the crown from the rail CoG [m].
    """
    d = float(p["rail"]["cg_depth"])
    alpha = math.atan(float(p["contact"]["inclination"]))
    return -d * math.sin(alpha), d * math.cos(alpha)


def build_moving_track(p: dict, wheelset_x: list[float], lateral: bool = False, rail_crown_y: float | None = None
                       ) -> tuple[list[Body], list[ForceElement], dict[str, str]]:
    """Track bodies and elements under each wheelset; returns (bodies, elements, {wheel name: rail body}).
    ``lateral=True`` adds the lateral and roll DOFs and elements (module docstring); ``rail_crown_y`` is then the
    lateral distance of the rail crowns from the track centre (default ``rail.lateral_position``).

    Parameters
    ----------
    p : dict
        Validated track parameter set (SI values: N/m, N s/m, kg, m).
    wheelset_x : list of float
        Longitudinal positions of the wheelsets in the vehicle frame [m].
    lateral : bool, optional
        Add the lateral and roll degrees of freedom.
    rail_crown_y : float, optional
        Lateral distance of the rail crowns from the track centre [m].

    Returns
    -------
    tuple
        Bodies, force elements and the map wheel name -> rail body name.
    """
    ra, sl, fa, ba = p["rail"], p["sleeper"], p["fastener"], p["ballast"]
    y0 = ra["lateral_position"]
    if lateral:
        y0 = float(rail_crown_y) if rail_crown_y is not None else y0
        alpha = math.atan(float(p["contact"]["inclination"]))
        ey, ez = rail_crown_offset(p)
        from .continuous_rail import lumped_track_support

        lumped = lumped_track_support(p)
        # the two pad halves (k_fz/2 each at +-half) have the roll stiffness k_fz half^2 = the lumped rail roll
        half = math.sqrt(lumped["rail_roll"] / float(fa["stiffness_z"]))
    bodies: list[Body] = []
    el: list[ForceElement] = []
    rails: dict[str, str] = {}
    for i, x in enumerate(wheelset_x):
        s_name = f"sleeper{i + 1}"
        bodies.append(Body(s_name, "sleeper", sl["mass"], (x, 0.0, -SLEEPER_CG_DEPTH),
                           ("y", "z", "roll") if lateral else ("z", "roll"),
                           {"roll": sl["roll_inertia"]}))
        for s, sy in (("L", 1.0), ("R", -1.0)):
            r_name = f"rail{i + 1}{s}"
            rails[f"{i + 1}{s}"] = r_name
            pg = (x, sy * y0, -SLEEPER_CG_DEPTH)
            ballast_z = ForceElement(f"ballast_z_{i + 1}{s}", "ballast", "z", None, pg, s_name, pg,
                                     ba["stiffness_z"], ba["damping_z"])
            if not lateral:
                pt = (x, sy * y0, 0.0)
                bodies.append(Body(r_name, "rail", ra["mass"], pt, ("z",)))
                el.append(ForceElement(f"fastener_z_{i + 1}{s}", "fastener", "z", s_name, pt, r_name, pt,
                                       fa["stiffness_z"], fa["damping_z"]))
                el.append(ballast_z)
                continue
            el.append(ballast_z)
            cg = (x, sy * (y0 - ey), -ez)
            bodies.append(Body(r_name, "rail", ra["mass"], cg, ("y", "z", "roll"), {"roll": ra["roll_inertia"]}))
            foot_y = y0 + RAIL_HEIGHT * math.sin(alpha)
            foot_z = -RAIL_HEIGHT * math.cos(alpha)
            for tag, off in (("g", -half), ("f", half)):  # gauge- and field-side halves of the pad
                pf = (x, sy * (foot_y + off), foot_z)
                el.append(ForceElement(f"fastener_z{tag}_{i + 1}{s}", "fastener", "z", s_name, pf, r_name, pf,
                                       0.5 * fa["stiffness_z"], 0.5 * fa["damping_z"]))
            pf = (x, sy * foot_y, foot_z)
            el.append(ForceElement(f"fastener_y_{i + 1}{s}", "fastener", "y", s_name, pf, r_name, pf,
                                   lumped["fastener_y"], lumped["fastener_cy"]))
            el.append(ForceElement(f"ballast_y_{i + 1}{s}", "ballast", "y", None, pg, s_name, pg,
                                   lumped["ballast_y"], lumped["ballast_cy"]))
    return bodies, el, rails


def rail_point_stiffness(p: dict) -> float:
    """Static vertical stiffness of one rail of the moving track (N/m): fastener and ballast in series.

    Parameters
    ----------
    p : dict
        Validated track parameter set (SI values: N/m, N s/m, kg, m).

    Returns
    -------
    float
        Vertical stiffness [N/m].
    """
    kf, kb = p["fastener"]["stiffness_z"], p["ballast"]["stiffness_z"]
    return kf * kb / (kf + kb)


def static_gauge_widening(p: dict, lateral_force: float, vertical_force: float, gauge: float = 1.435) -> float:
    """Loaded-gauge widening (m) of the lateral moving track under a static wheelset load: ``lateral_force`` (N)
    outward at the crown of each rail and ``vertical_force`` (N) down, as a gauge restraint test applies them
    (49 CFR 213.110: GRMS, PTLF). Solved on the assembled stiffness matrix; the widening is measured at the gauge
    point 14 mm below the running surface (EN 13848-1), rail lateral and roll motion included.

    Parameters
    ----------
    p : dict
        Validated track parameter set (SI values: N/m, N s/m, kg, m).
    lateral_force : float
        Outward lateral force at each rail crown [N].
    vertical_force : float
        Downward vertical force on each rail [N].
    gauge : float, optional
        Track gauge [m].

    Returns
    -------
    float
        Gauge widening [m].
    """
    import numpy as np

    from ..solver.variants.full_diagnostics import GAUGE_POINT_DEPTH
    from ..solver.system import DofMap, pack_elements, stiffness_matrix

    bodies, els, _ = build_moving_track(p, [0.0], lateral=True, rail_crown_y=0.5 * gauge)
    dm = DofMap(bodies)
    K = stiffness_matrix(pack_elements(dm, els), dm.ndof)
    ey, ez = rail_crown_offset(p)
    F = np.zeros(dm.ndof)
    for r, sy in (("rail1L", 1.0), ("rail1R", -1.0)):
        F[dm.index(r, "y")] += sy * lateral_force
        F[dm.index(r, "z")] -= vertical_force
        # moment about the rail CoG of the crown forces (crown at y = sy*ey, z = ez from the CoG)
        F[dm.index(r, "roll")] += sy * ey * (-vertical_force) - ez * sy * lateral_force
    u = np.linalg.solve(K, F)
    h = ez - GAUGE_POINT_DEPTH  # gauge point above the rail CoG
    return float(sum(sy * (u[dm.index(r, "y")] - h * u[dm.index(r, "roll")])
                     for r, sy in (("rail1L", 1.0), ("rail1R", -1.0))))
