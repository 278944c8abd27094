"""The Bo-Bo locomotive of Ye et al. (2021), Section 2.1 / Table A1, as bodies and force elements (data).

Registered as the vehicle topology ``"bobo"`` (:func:`assemble_bobo`, parameter schema :data:`BOBO_SCHEMA`; see
:mod:`trackdamage.vehicle.registry`), the default of a parameter set that names no topology.

Bodies (vehicle frame, see :mod:`trackdamage.solver.system` for axes and signs):

* ``carbody``: x, z, roll, pitch.
* ``bogie1`` (front, x = +pivot/2), ``bogie2`` (rear): x, z, roll, pitch.
* ``wheelset1`` ... ``wheelset4`` (1 leads, at x = +pivot/2 + wheel_base/2): x, z, roll, spin. The Table A1
  "wheelset pitch moment of inertia" (573 kg m^2) is the inertia about the axle, i.e. of ``spin``.
* ``motor1`` ... ``motor4`` (one per axle, CoG ``cg_offset`` from the axle towards the bogie centre): x, z, pitch.

Force elements (each a 1-D spring-damper, see :class:`~trackdamage.solver.system.ForceElement`):

* primary, per axlebox (2 per wheelset at y = +-lateral_position): vertical flexi-coil pair + vertical damper
  + vertical bump stop; longitudinal rod (x) at ``height``.
* secondary, per bogie side: ``springs_per_side`` flexi-coil springs (z and x), one vertical damper carrying the
  vertical bump stop; one traction rod (x) per bogie at ``traction_rod_height``.
* motor suspension, parameter ``[motor] suspension``:

  - ``"axle_hung"`` (nose-suspended, default): suspension bearing on the axle (z and x, quasi-rigid) + nose link to
    the bogie frame (z) at ``nose_offset`` from the axle. Statically the axle carries
    ``(1 - cg_offset/nose_offset)`` of the motor weight (half with the defaults): that part is unsprung.
  - ``"frame_mounted"``: two vertical mounts and one longitudinal mount to the bogie frame; the motor is sprung.

Lateral model (engine II, ``build_bobo(p, lateral=True)``): the carbody, bogies and wheelsets get ``y`` and ``yaw``,
the motors ``y``; added elements (all along ``"y"``):

* primary, per axlebox: lateral flexi-coil shear ``stiffness_y``/``damping_y`` with the axlebox lateral bump stop
  (``lateral_bump_clearance``/``lateral_bump_stiffness``, Section 2.1 primary item 4) at the spring height. The
  existing longitudinal rods at +-lateral_position give the wheelset's yaw stiffness in the bogie.
* secondary, per spring: lateral shear ``stiffness_y``; two lateral dampers per bogie at its ends (x = bogie centre
  +- ``lateral_damper_offset``), which also damp bogie yaw (Section 2.1 secondary item 2); one lateral bump stop
  bogie-carbody per bogie (item 5).
* motor: the axle-hung motor is guided laterally by its suspension bearings on the axle (``bearing_stiffness``
  along y); its yaw about the axle is not a DOF (it would need the nose link's lateral data, which the paper does
  not give), so its lateral mass moves with the axle through the stiff bearing. A frame-mounted motor gets a lateral
  mount to the bogie (``mount_stiffness``).
"""

from __future__ import annotations

from typing import Any

from ..solver.system import Body, ForceElement
from .model import SIDES, VehicleModel, WheelDef
from .registry import register_vehicle_topology

__all__ = ["BOBO_SCHEMA", "WheelDef", "build_bobo", "assemble_bobo", "unsprung_motor_fraction", "vehicle_mass",
           "wheelset_positions"]

#: the parameter schema of a Bo-Bo locomotive (format: :func:`trackdamage.params.load_parameter_set`)
BOBO_SCHEMA: dict[str, dict[str, Any]] = {
    "carbody": {"mass": "pos", "roll_inertia": "pos", "pitch_inertia": "pos", "yaw_inertia": "pos",
                "cg_height": "pos"},
    "bogie": {"mass": "pos", "roll_inertia": "pos", "pitch_inertia": "pos", "yaw_inertia": "pos",
              "cg_height": "pos", "pivot_distance": "pos", "wheel_base": "pos"},
    "wheelset": {"mass": "pos", "roll_inertia": "pos", "spin_inertia": "pos", "yaw_inertia": "pos",
                 "wheel_radius": "pos", "gauge": "pos", "contact_half_distance": "pos"},
    "motor": {"mass": "pos", "roll_inertia": "pos", "pitch_inertia": "pos", "yaw_inertia": "pos",
              "suspension": ("axle_hung", "frame_mounted"), "cg_offset": "nonneg", "nose_offset": "pos",
              "bearing_stiffness": "pos", "bearing_damping": "nonneg", "nose_stiffness": "pos",
              "nose_damping": "nonneg", "mount_stiffness": "pos", "mount_damping": "nonneg"},
    "primary": {"stiffness_x": "pos", "stiffness_y": "pos", "stiffness_z": "pos", "damping_z": "nonneg",
                "damping_x": "nonneg", "lateral_position": "pos", "height": "pos", "bump_clearance": "pos",
                "bump_stiffness": "nonneg", "damping_y": "nonneg", "lateral_bump_clearance": "pos",
                "lateral_bump_stiffness": "nonneg"},
    "secondary": {"stiffness_x": "pos", "stiffness_y": "pos", "stiffness_z": "pos", "springs_per_side": "int+",
                  "spring_spacing": "nonneg", "lateral_position": "pos", "height": "pos", "damping_z": "nonneg",
                  "damping_x": "nonneg", "traction_rod_stiffness": "pos", "traction_rod_damping": "nonneg",
                  "traction_rod_height": "pos", "bump_clearance": "pos", "bump_stiffness": "nonneg",
                  "lateral_damping": "nonneg", "lateral_damper_offset": "nonneg", "lateral_damper_height": "pos",
                  "lateral_bump_clearance": "pos", "lateral_bump_stiffness": "nonneg"},
    "drive": {"torque": "real"},
}


def wheelset_positions(p: dict) -> list[float]:
    """x of wheelsets 1..4 (vehicle frame, m): 1 leads. From Table A1 pivot distance and wheel base.

    Parameters
    ----------
    p : dict
        Validated vehicle parameter set (lengths in m).

    Returns
    -------
    list of float
        Positions [m].
    """
    xb = 0.5 * p["bogie"]["pivot_distance"]
    a = 0.5 * p["bogie"]["wheel_base"]
    return [xb + a, xb - a, -xb + a, -xb - a]


def unsprung_motor_fraction(p: dict) -> float:
    """Static share of the motor weight carried by the axle (0 for frame-mounted motors), lever rule.

    Parameters
    ----------
    p : dict
        Validated vehicle parameter set.

    Returns
    -------
    float
        Fraction [1], in [0, 1].
    """
    m = p["motor"]
    if m["suspension"] == "frame_mounted":
        return 0.0
    return 1.0 - m["cg_offset"] / m["nose_offset"]


def build_bobo(p: dict, lateral: bool = False) -> tuple[list[Body], list[ForceElement], list[WheelDef]]:
    """Bodies, force elements and wheels of the Bo-Bo locomotive from a validated vehicle parameter set ``p``;
    ``lateral=True`` adds the lateral and yaw DOFs and elements (module docstring).

    Parameters
    ----------
    p : dict
        Validated vehicle parameter set (SI values: kg, kg m², m, N/m, N s/m).
    lateral : bool, optional
        Add the lateral and yaw degrees of freedom.

    Returns
    -------
    tuple
        Bodies, force elements and wheel definitions.
    """
    cb, bg, ws, mo = p["carbody"], p["bogie"], p["wheelset"], p["motor"]
    pr, se = p["primary"], p["secondary"]
    R0 = ws["wheel_radius"]
    xb = 0.5 * bg["pivot_distance"]
    bogie_x = [xb, -xb]
    xw = wheelset_positions(p)

    dofs_main = ("x", "y", "z", "roll", "pitch", "yaw") if lateral else ("x", "z", "roll", "pitch")
    dofs_ws = ("x", "y", "z", "roll", "yaw", "spin") if lateral else ("x", "z", "roll", "spin")
    dofs_motor = ("x", "y", "z", "pitch") if lateral else ("x", "z", "pitch")
    bodies: list[Body] = [
        Body("carbody", "carbody", cb["mass"], (0.0, 0.0, cb["cg_height"]), dofs_main,
             {"roll": cb["roll_inertia"], "pitch": cb["pitch_inertia"], "yaw": cb["yaw_inertia"]}),
    ]
    for j in range(2):
        bodies.append(Body(f"bogie{j + 1}", "bogie", bg["mass"], (bogie_x[j], 0.0, bg["cg_height"]),
                           dofs_main,
                           {"roll": bg["roll_inertia"], "pitch": bg["pitch_inertia"], "yaw": bg["yaw_inertia"]}))
    motor_x = []
    for i in range(4):
        bodies.append(Body(f"wheelset{i + 1}", "wheelset", ws["mass"], (xw[i], 0.0, R0), dofs_ws,
                           {"roll": ws["roll_inertia"], "spin": ws["spin_inertia"], "yaw": ws["yaw_inertia"]}))
    for i in range(4):
        jb = 0 if i < 2 else 1
        towards = 1.0 if bogie_x[jb] > xw[i] else -1.0
        motor_x.append(xw[i] + towards * mo["cg_offset"])
        bodies.append(Body(f"motor{i + 1}", "motor", mo["mass"], (motor_x[i], 0.0, R0), dofs_motor,
                           {"roll": mo["roll_inertia"], "pitch": mo["pitch_inertia"], "yaw": mo["yaw_inertia"]}))

    el: list[ForceElement] = []
    # primary suspension, per axlebox
    for i in range(4):
        w, b = f"wheelset{i + 1}", f"bogie{1 if i < 2 else 2}"
        for s, sy in SIDES:
            y = sy * pr["lateral_position"]
            pz = (xw[i], y, R0)
            el.append(ForceElement(f"primary_z_{i + 1}{s}", "primary", "z", w, pz, b, pz, pr["stiffness_z"],
                                   pr["damping_z"], pr["bump_clearance"], pr["bump_stiffness"]))
            px = (xw[i], y, pr["height"])
            el.append(ForceElement(f"primary_x_{i + 1}{s}", "primary", "x", w, px, b, px, pr["stiffness_x"],
                                   pr["damping_x"]))
    # secondary suspension, per bogie side
    n = se["springs_per_side"]
    for j in range(2):
        b = f"bogie{j + 1}"
        for s, sy in SIDES:
            y = sy * se["lateral_position"]
            for k in range(n):
                x = bogie_x[j] + (k - 0.5 * (n - 1)) * se["spring_spacing"]
                pt = (x, y, se["height"])
                el.append(ForceElement(f"secondary_z_{j + 1}{s}{k + 1}", "secondary", "z", b, pt, "carbody", pt,
                                       se["stiffness_z"], 0.0))
                el.append(ForceElement(f"secondary_x_{j + 1}{s}{k + 1}", "secondary", "x", b, pt, "carbody", pt,
                                       se["stiffness_x"], se["damping_x"] / n))
            pt = (bogie_x[j], y, se["height"])
            el.append(ForceElement(f"secondary_damper_{j + 1}{s}", "secondary", "z", b, pt, "carbody", pt, 0.0,
                                   se["damping_z"], se["bump_clearance"], se["bump_stiffness"]))
        pt = (bogie_x[j], 0.0, se["traction_rod_height"])
        el.append(ForceElement(f"traction_rod_{j + 1}", "traction_rod", "x", b, pt, "carbody", pt,
                               se["traction_rod_stiffness"], se["traction_rod_damping"]))
    # motor suspension
    for i in range(4):
        w, b, m = f"wheelset{i + 1}", f"bogie{1 if i < 2 else 2}", f"motor{i + 1}"
        towards = 1.0 if motor_x[i] > xw[i] else -1.0
        if mo["suspension"] == "axle_hung":
            pa = (xw[i], 0.0, R0)
            el.append(ForceElement(f"motor_bearing_z_{i + 1}", "motor", "z", w, pa, m, pa, mo["bearing_stiffness"],
                                   mo["bearing_damping"]))
            el.append(ForceElement(f"motor_bearing_x_{i + 1}", "motor", "x", w, pa, m, pa, mo["bearing_stiffness"],
                                   mo["bearing_damping"]))
            pn = (xw[i] + towards * mo["nose_offset"], 0.0, R0)
            el.append(ForceElement(f"motor_nose_z_{i + 1}", "motor", "z", b, pn, m, pn, mo["nose_stiffness"],
                                   mo["nose_damping"]))
        else:
            for k, dx in enumerate((-0.3, 0.3)):
                pt = (motor_x[i] + dx, 0.0, R0)
                el.append(ForceElement(f"motor_mount_z_{i + 1}{k + 1}", "motor", "z", b, pt, m, pt,
                                       mo["mount_stiffness"], mo["mount_damping"]))
            pt = (motor_x[i], 0.0, R0)
            el.append(ForceElement(f"motor_mount_x_{i + 1}", "motor", "x", b, pt, m, pt, mo["mount_stiffness"],
                                   mo["mount_damping"]))

    if lateral:
        el += _lateral_elements(p, xw, bogie_x, motor_x)
    wheels = [WheelDef(f"{i + 1}{s}", f"wheelset{i + 1}", i + 1, s, sy * ws["contact_half_distance"], xw[i])
              for i in range(4) for s, sy in SIDES]
    return bodies, el, wheels


def _lateral_elements(p: dict, xw: list[float], bogie_x: list[float], motor_x: list[float]) -> list[ForceElement]:
    """The lateral force elements of engine II (module docstring)."""
    pr, se, mo = p["primary"], p["secondary"], p["motor"]
    R0 = p["wheelset"]["wheel_radius"]
    el: list[ForceElement] = []
    for i in range(4):
        w, b = f"wheelset{i + 1}", f"bogie{1 if i < 2 else 2}"
        for s, sy in SIDES:
            pt = (xw[i], sy * pr["lateral_position"], pr["height"])
            el.append(ForceElement(f"primary_y_{i + 1}{s}", "primary", "y", w, pt, b, pt, pr["stiffness_y"],
                                   pr["damping_y"], pr["lateral_bump_clearance"], pr["lateral_bump_stiffness"]))
    n = se["springs_per_side"]
    for j in range(2):
        b = f"bogie{j + 1}"
        for s, sy in SIDES:
            y = sy * se["lateral_position"]
            for k in range(n):
                x = bogie_x[j] + (k - 0.5 * (n - 1)) * se["spring_spacing"]
                pt = (x, y, se["height"])
                el.append(ForceElement(f"secondary_y_{j + 1}{s}{k + 1}", "secondary", "y", b, pt, "carbody", pt,
                                       se["stiffness_y"], 0.0))
        for e, dx in (("F", 1.0), ("B", -1.0)):
            pt = (bogie_x[j] + dx * se["lateral_damper_offset"], 0.0, se["lateral_damper_height"])
            el.append(ForceElement(f"secondary_lateral_damper_{j + 1}{e}", "secondary", "y", b, pt, "carbody", pt,
                                   0.0, se["lateral_damping"]))
        pt = (bogie_x[j], 0.0, se["height"])
        el.append(ForceElement(f"secondary_lateral_bump_{j + 1}", "secondary", "y", b, pt, "carbody", pt, 0.0, 0.0,
                               se["lateral_bump_clearance"], se["lateral_bump_stiffness"]))
    for i in range(4):
        w, b, m = f"wheelset{i + 1}", f"bogie{1 if i < 2 else 2}", f"motor{i + 1}"
        if mo["suspension"] == "axle_hung":
            pa = (xw[i], 0.0, R0)
            el.append(ForceElement(f"motor_bearing_y_{i + 1}", "motor", "y", w, pa, m, pa, mo["bearing_stiffness"],
                                   mo["bearing_damping"]))
        else:
            pt = (motor_x[i], 0.0, R0)
            el.append(ForceElement(f"motor_mount_y_{i + 1}", "motor", "y", b, pt, m, pt, mo["mount_stiffness"],
                                   mo["mount_damping"]))
    return el


def vehicle_mass(p: dict) -> float:
    """Total mass of the locomotive (kg): carbody + 2 bogies + 4 wheelsets + 4 motors (Table A1).

    Parameters
    ----------
    p : dict
        Validated vehicle parameter set (masses in kg).

    Returns
    -------
    float
        Mass [kg].
    """
    return (p["carbody"]["mass"] + 2 * p["bogie"]["mass"] + 4 * p["wheelset"]["mass"] + 4 * p["motor"]["mass"])


def assemble_bobo(p: dict, lateral: bool = False) -> VehicleModel:
    """The Bo-Bo locomotive as a :class:`~trackdamage.vehicle.model.VehicleModel` (registered as ``"bobo"``).

    Bodies, elements and wheels are :func:`build_bobo`'s, in its order. Each axle's drive torque is reacted by its
    bogie frame; the static wheel load is :func:`vehicle_mass` g / 8; the unsprung mass per wheel is half the
    wheelset plus the unsprung share (:func:`unsprung_motor_fraction`) of its motor.

    Parameters
    ----------
    p : dict
        Validated Bo-Bo parameter set (:data:`BOBO_SCHEMA`, SI units).
    lateral : bool
        Add the lateral and yaw DOFs and elements of engine II.
    """
    bodies, elements, wheels = build_bobo(p, lateral)
    reaction = {f"wheelset{i + 1}": f"bogie{1 if i < 2 else 2}" for i in range(4)}
    ws = p["wheelset"]
    return VehicleModel.from_parts(
        "bobo", bodies, elements, wheels, reaction_body=reaction, mass=vehicle_mass(p),
        unsprung_mass_per_wheel=0.5 * (ws["mass"] + unsprung_motor_fraction(p) * p["motor"]["mass"]),
        wheel_radius=ws["wheel_radius"], gauge=ws["gauge"])


register_vehicle_topology("bobo", assemble_bobo, BOBO_SCHEMA)
