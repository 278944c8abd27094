"""A vehicle as data: its bodies, suspension force elements and wheels, plus the topology the engine needs.

:class:`VehicleModel` is what a topology builder (:mod:`trackdamage.vehicle.registry`) returns: the bodies and force
elements of :mod:`trackdamage.solver.system`, the wheels (:class:`WheelDef`) and, derived from them once, the
wheelsets, the wheel pairs, the body reacting each axle's drive torque, the masses and the bodies perturbed in a
stability study. Nothing in it depends on a particular vehicle: the Bo-Bo locomotive
(:mod:`trackdamage.vehicle.bobo`) and the two-axle wagon (:mod:`trackdamage.vehicle.two_axle`) are two instances.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import InputError
from ..solver.system import Body, ForceElement

__all__ = ["WheelDef", "VehicleModel", "SIDES", "LATERAL_BODY_KINDS"]

SIDES = (("L", 1.0), ("R", -1.0))  # y positive to the left (ISO 8855 vehicle axes, trackdamage.solver.system)
#: body kinds perturbed laterally by a stability study (carbody, bogie frames, wheelsets; not the motors, whose
#: lateral motion follows the axle through stiff bearings)
LATERAL_BODY_KINDS = ("carbody", "bogie", "wheelset")


@dataclass(frozen=True)
class WheelDef:
    """One wheel: name as in the paper (``"1R"``), its wheelset body, lateral position of its contact (m), side."""

    name: str
    wheelset: str
    wheelset_number: int
    side: str
    y: float
    x: float  # longitudinal position of the wheelset (vehicle frame, m)


@dataclass(frozen=True)
class VehicleModel:
    """One vehicle's bodies, force elements and wheels with the topology derived from them.

    Build it with :meth:`from_parts` (which derives and checks the topology) rather than field by field.

    Attributes
    ----------
    topology : str
        Name of the registered topology builder (``"bobo"``, ``"two_axle"``, ...).
    bodies, elements, wheels : list
        :class:`~trackdamage.solver.system.Body`, :class:`~trackdamage.solver.system.ForceElement` and
        :class:`WheelDef` lists, in the order the builder gives them (the engine's DOF order follows ``bodies``).
    wheelset_names : tuple of str
        Wheelset bodies in the order of the wheels (wheelset 1 leads).
    wheel_names : tuple of str
        Wheel names, in wheel order (``"1L", "1R", ...``).
    wheelset_of_wheel : tuple of int
        Index into ``wheelset_names`` of each wheel.
    wheel_pairs : tuple of (int, int)
        (left, right) wheel index of each wheelset.
    bogie_of_wheelset : tuple of (str or None)
        Body that reacts each wheelset's drive torque (its bogie frame, or the carbody of a vehicle without bogies);
        None: the torque is reacted by nothing modelled.
    mass : float
        Total vehicle mass (kg).
    unsprung_mass_per_wheel : float
        Unsprung mass per wheel (kg): half a wheelset plus the unsprung share of what rides on the axle.
    wheel_radius : float
        Nominal rolling radius (m).
    gauge : float
        Track gauge the wheelsets are made for (m).
    lateral_bodies : tuple of str
        Bodies with a lateral (y) DOF in the lateral model that a stability study perturbs, in vehicle order.
    """

    topology: str
    bodies: list[Body]
    elements: list[ForceElement]
    wheels: list[WheelDef]
    wheelset_names: tuple[str, ...]
    wheel_names: tuple[str, ...]
    wheelset_of_wheel: tuple[int, ...]
    wheel_pairs: tuple[tuple[int, int], ...]
    bogie_of_wheelset: tuple[str | None, ...]
    mass: float
    unsprung_mass_per_wheel: float
    wheel_radius: float
    gauge: float
    lateral_bodies: tuple[str, ...]

    @classmethod
    def from_parts(cls, topology: str, bodies: list[Body], elements: list[ForceElement], wheels: list[WheelDef], *,
                   reaction_body: dict[str, str | None], mass: float, unsprung_mass_per_wheel: float,
                   wheel_radius: float, gauge: float, lateral_bodies: tuple[str, ...] | None = None
                   ) -> "VehicleModel":
        """Derive the topology from bodies, elements and wheels, check it, and return the model.

        Parameters
        ----------
        topology : str
            Registered name of the builder.
        bodies, elements, wheels : list
            As described in the class docstring; kept in the given order.
        reaction_body : dict
            Wheelset body name -> body reacting its drive torque (None for none).
        mass : float
            Total mass (kg), > 0.
        unsprung_mass_per_wheel : float
            Unsprung mass per wheel (kg), > 0.
        wheel_radius, gauge : float
            Nominal rolling radius and gauge (m), > 0.
        lateral_bodies : tuple of str, optional
            Default: the bodies whose kind is in :data:`LATERAL_BODY_KINDS`, in body order.

        Raises
        ------
        InputError
            A wheel on an unknown body, a wheelset without exactly one left and one right wheel, an element or a
            reaction naming an unknown body, or a non-positive mass, radius or gauge.
        """
        names = [b.name for b in bodies]
        known = set(names)
        for label, v in (("mass", mass), ("unsprung_mass_per_wheel", unsprung_mass_per_wheel),
                         ("wheel_radius", wheel_radius), ("gauge", gauge)):
            if not (isinstance(v, (int, float)) and v > 0.0):
                raise InputError(f"vehicle {topology}: {label} must be > 0, got {v!r}")
        for e in elements:
            for b in (e.body_a, e.body_b):
                if b is not None and b not in known:
                    raise InputError(f"vehicle {topology}: element {e.name} names unknown body {b!r}")
        ws_names: list[str] = []
        for w in wheels:
            if w.wheelset not in known:
                raise InputError(f"vehicle {topology}: wheel {w.name} is on unknown body {w.wheelset!r}")
            if w.wheelset not in ws_names:
                ws_names.append(w.wheelset)
        if not wheels:
            raise InputError(f"vehicle {topology}: no wheels")
        of_wheel = tuple(ws_names.index(w.wheelset) for w in wheels)
        pairs = []
        for j, ws in enumerate(ws_names):
            left = [i for i, w in enumerate(wheels) if of_wheel[i] == j and w.side == "L"]
            right = [i for i, w in enumerate(wheels) if of_wheel[i] == j and w.side == "R"]
            if len(left) != 1 or len(right) != 1:
                raise InputError(f"vehicle {topology}: wheelset {ws} needs one L and one R wheel, got "
                                 f"{len(left)} L and {len(right)} R")
            pairs.append((left[0], right[0]))
        react = []
        for ws in ws_names:
            r = reaction_body.get(ws)
            if r is not None and r not in known:
                raise InputError(f"vehicle {topology}: the torque of {ws} is reacted by unknown body {r!r}")
            react.append(r)
        if lateral_bodies is None:
            lateral_bodies = tuple(b.name for b in bodies if b.kind in LATERAL_BODY_KINDS)
        for b in lateral_bodies:
            if b not in known:
                raise InputError(f"vehicle {topology}: lateral body {b!r} is not a body")
        return cls(topology, list(bodies), list(elements), list(wheels), tuple(ws_names),
                   tuple(w.name for w in wheels), of_wheel, tuple(pairs), tuple(react), mass,
                   unsprung_mass_per_wheel, wheel_radius, gauge, tuple(lateral_bodies))

    @property
    def n_wheels(self) -> int:
        """Number of wheels."""
        return len(self.wheels)

    @property
    def wheelset_x(self) -> list[float]:
        """Longitudinal position of each wheelset (vehicle frame, m), in ``wheelset_names`` order."""
        return [self.wheels[left].x for left, _ in self.wheel_pairs]

    def static_wheel_load(self, g: float) -> float:
        """Nominal static wheel load (N): the vehicle's weight shared equally by its wheels, ``mass g / n_wheels``.

        Parameters
        ----------
        g : float
            Gravitational acceleration (m/s^2).
        """
        return self.mass * g / len(self.wheels)

    def other_wheel(self, w: int) -> int:
        """Index of the other wheel of wheel ``w``'s wheelset (e.g. the healthy wheel opposite a flat one).

        Parameters
        ----------
        w : int
            Wheel index (0-based, wheel order).
        """
        if not (isinstance(w, int) and 0 <= w < len(self.wheels)):
            raise InputError(f"wheel index must be in 0..{len(self.wheels) - 1}, got {w!r}")
        left, right = self.wheel_pairs[self.wheelset_of_wheel[w]]
        return right if w == left else left

    def drive_torques(self, T: float) -> dict:
        """Constant axle torque on every wheelset, reacted by its :attr:`bogie_of_wheelset` body.

        Parameters
        ----------
        T : float
            Torque per axle (N m), + traction, - braking.

        Returns
        -------
        dict
            ``{"wheelset1": T, "wheelset1:reaction": "bogie1", ...}`` as
            :func:`trackdamage.solver.model.build_model` takes it (no ``:reaction`` key where the reaction body is
            None); empty for ``T == 0``.
        """
        torques: dict = {}
        if T != 0.0:
            for ws, r in zip(self.wheelset_names, self.bogie_of_wheelset):
                torques[ws] = T
                if r is not None:
                    torques[f"{ws}:reaction"] = r
        return torques
