"""A two-axle wagon: one carbody on two wheelsets, no bogies (the worked example of a registered vehicle topology).

Bodies (vehicle frame and signs of :mod:`trackdamage.solver.system`):

* ``carbody`` (x = 0): x, z, roll, pitch; with ``lateral=True`` also y, yaw.
* ``wheelset1`` (leading, x = +wheel_base/2), ``wheelset2`` (x = -wheel_base/2): x, z, roll, spin; with
  ``lateral=True`` also y, yaw.

Force elements, per axlebox (2 per wheelset, at y = +-``lateral_position``), between the wheelset and the carbody
(the primary suspension is the only one; e.g. the UIC double-link suspension with leaf springs of two-axle freight
wagons, Iwnicki (ed.), *Handbook of Railway Vehicle Dynamics*, CRC Press 2006, ch. 3), each a linear spring-damper
(:class:`~trackdamage.solver.system.ForceElement`):

* vertical (z) at the axle centre, with the vertical bump stop;
* longitudinal (x) at the link height ``height``; the pair at +-lateral_position gives the wheelset's yaw stiffness;
* lateral (y, lateral model only) at ``height``, with the lateral bump stop.

Each axle's drive or brake torque is reacted by the carbody (the axleboxes are guided in it). Wheels ``1L, 1R, 2L,
2R`` as the Bo-Bo's. Parameters: ``params/example_two_axle_wagon.toml``, schema :data:`TWO_AXLE_SCHEMA`.
"""

from __future__ import annotations

from typing import Any

from ..solver.system import Body, ForceElement
from .model import SIDES, VehicleModel, WheelDef
from .registry import register_vehicle_topology

__all__ = ["TWO_AXLE_SCHEMA", "build_two_axle", "two_axle_mass"]

#: parameter schema (format: :func:`trackdamage.params.load_parameter_set`)
TWO_AXLE_SCHEMA: dict[str, dict[str, Any]] = {
    "carbody": {"mass": "pos", "roll_inertia": "pos", "pitch_inertia": "pos", "yaw_inertia": "pos",
                "cg_height": "pos", "wheel_base": "pos"},
    "wheelset": {"mass": "pos", "roll_inertia": "pos", "spin_inertia": "pos", "yaw_inertia": "pos",
                 "wheel_radius": "pos", "gauge": "pos", "contact_half_distance": "pos"},
    "primary": {"stiffness_x": "pos", "stiffness_y": "pos", "stiffness_z": "pos", "damping_x": "nonneg",
                "damping_y": "nonneg", "damping_z": "nonneg", "lateral_position": "pos", "height": "pos",
                "bump_clearance": "pos", "bump_stiffness": "nonneg", "lateral_bump_clearance": "pos",
                "lateral_bump_stiffness": "nonneg"},
    "drive": {"torque": "real"},
}


def two_axle_mass(p: dict) -> float:
    """Total mass of the wagon (kg): carbody (with its payload) + 2 wheelsets.

    Parameters
    ----------
    p : dict
        Validated parameter set (:data:`TWO_AXLE_SCHEMA`, SI units).
    """
    return p["carbody"]["mass"] + 2 * p["wheelset"]["mass"]


def build_two_axle(p: dict, lateral: bool = False) -> VehicleModel:
    """The two-axle wagon (module docstring) as a :class:`~trackdamage.vehicle.model.VehicleModel`.

    Parameters
    ----------
    p : dict
        Validated parameter set (:data:`TWO_AXLE_SCHEMA`, SI units).
    lateral : bool
        Add the lateral and yaw DOFs and the lateral elements (engine II).
    """
    cb, ws, pr = p["carbody"], p["wheelset"], p["primary"]
    R0 = ws["wheel_radius"]
    a = 0.5 * cb["wheel_base"]
    xw = [a, -a]  # wheelset 1 leads
    dofs_cb = ("x", "y", "z", "roll", "pitch", "yaw") if lateral else ("x", "z", "roll", "pitch")
    dofs_ws = ("x", "y", "z", "roll", "yaw", "spin") if lateral else ("x", "z", "roll", "spin")
    bodies = [Body("carbody", "carbody", cb["mass"], (0.0, 0.0, cb["cg_height"]), dofs_cb,
                   {"roll": cb["roll_inertia"], "pitch": cb["pitch_inertia"], "yaw": cb["yaw_inertia"]})]
    for i in range(2):
        bodies.append(Body(f"wheelset{i + 1}", "wheelset", ws["mass"], (xw[i], 0.0, R0), dofs_ws,
                           {"roll": ws["roll_inertia"], "spin": ws["spin_inertia"], "yaw": ws["yaw_inertia"]}))
    el: list[ForceElement] = []
    for i in range(2):
        w = f"wheelset{i + 1}"
        for s, sy in SIDES:
            y = sy * pr["lateral_position"]
            pz = (xw[i], y, R0)
            el.append(ForceElement(f"primary_z_{i + 1}{s}", "primary", "z", w, pz, "carbody", pz, pr["stiffness_z"],
                                   pr["damping_z"], pr["bump_clearance"], pr["bump_stiffness"]))
            px = (xw[i], y, pr["height"])
            el.append(ForceElement(f"primary_x_{i + 1}{s}", "primary", "x", w, px, "carbody", px, pr["stiffness_x"],
                                   pr["damping_x"]))
    if lateral:
        for i in range(2):
            w = f"wheelset{i + 1}"
            for s, sy in SIDES:
                pt = (xw[i], sy * pr["lateral_position"], pr["height"])
                el.append(ForceElement(f"primary_y_{i + 1}{s}", "primary", "y", w, pt, "carbody", pt,
                                       pr["stiffness_y"], pr["damping_y"], pr["lateral_bump_clearance"],
                                       pr["lateral_bump_stiffness"]))
    wheels = [WheelDef(f"{i + 1}{s}", f"wheelset{i + 1}", i + 1, s, sy * ws["contact_half_distance"], xw[i])
              for i in range(2) for s, sy in SIDES]
    return VehicleModel.from_parts(
        "two_axle", bodies, el, wheels, reaction_body={"wheelset1": "carbody", "wheelset2": "carbody"},
        mass=two_axle_mass(p), unsprung_mass_per_wheel=0.5 * ws["mass"], wheel_radius=R0, gauge=ws["gauge"])


register_vehicle_topology("two_axle", build_two_axle, TWO_AXLE_SCHEMA)
