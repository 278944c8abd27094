"""The vehicle registry: topology name -> (builder, parameter schema).

A vehicle parameter TOML names its topology (``topology = "two_axle"``; absent: ``"bobo"``, the Bo-Bo locomotive).
:func:`trackdamage.params.load_vehicle` validates the file against that topology's schema, and
:func:`assemble_vehicle` calls its builder to get a :class:`~trackdamage.vehicle.model.VehicleModel`. Adding a vehicle
is one module that defines a builder and a schema and calls :func:`register_vehicle_topology` (see
``docs/architecture.md``). This module imports nothing from the parameter loader, so the loader may import it.
"""

from __future__ import annotations

from typing import Any, Callable

from ..errors import InputError
from .model import VehicleModel

__all__ = ["DEFAULT_TOPOLOGY", "register_vehicle_topology", "assemble_vehicle", "vehicle_topologies",
           "topology_schema"]

#: topology of a vehicle parameter set that names none
DEFAULT_TOPOLOGY = "bobo"

Builder = Callable[[dict, bool], VehicleModel]
_REGISTRY: dict[str, tuple[Builder, dict[str, dict[str, Any]]]] = {}


def register_vehicle_topology(name: str, builder: Builder, schema: dict[str, dict[str, Any]],
                              replace: bool = False) -> None:
    """Register a vehicle topology.

    Parameters
    ----------
    name : str
        Topology name, as a parameter TOML gives it in its top-level ``topology`` key.
    builder : callable
        ``builder(params: dict, lateral: bool) -> VehicleModel``; ``params`` is the validated parameter set (SI
        units), ``lateral=True`` asks for the lateral (engine II) DOFs and elements.
    schema : dict
        ``{section: {key: kind}}`` in the format of :data:`trackdamage.params.VEHICLE_SCHEMA` (kinds ``"pos"``,
        ``"nonneg"``, ``"real"``, ``"int+"``, ``"bool"``, ``"str"`` or a tuple of allowed strings).
    replace : bool
        Allow replacing an existing registration of ``name`` by a different builder.

    Raises
    ------
    InputError
        Empty name, builder not callable, schema not a dict of dicts, or ``name`` already registered with another
        builder (and ``replace`` false).
    """
    if not isinstance(name, str) or not name:
        raise InputError(f"vehicle topology name must be a non-empty string, got {name!r}")
    if not callable(builder):
        raise InputError(f"vehicle topology {name!r}: builder must be callable, got {builder!r}")
    if not (isinstance(schema, dict) and schema and all(isinstance(v, dict) for v in schema.values())):
        raise InputError(f"vehicle topology {name!r}: schema must be a non-empty dict of sections, got {schema!r}")
    old = _REGISTRY.get(name)
    if old is not None and old[0] is not builder and not replace:
        raise InputError(f"vehicle topology {name!r} is already registered (pass replace=True to replace it)")
    _REGISTRY[name] = (builder, schema)


def vehicle_topologies() -> list[str]:
    """Names of the registered vehicle topologies, sorted."""
    return sorted(_REGISTRY)


def _entry(name: str) -> tuple[Builder, dict]:
    if name not in _REGISTRY:
        raise InputError(f"unknown vehicle topology {name!r}: registered are {', '.join(vehicle_topologies())}")
    return _REGISTRY[name]


def topology_schema(name: str) -> dict[str, dict[str, Any]]:
    """The parameter schema of topology ``name`` (InputError naming it if unknown).

    Parameters
    ----------
    name : str
        A registered topology name.
    """
    return _entry(name)[1]


def assemble_vehicle(params: dict, lateral: bool = False) -> VehicleModel:
    """The :class:`~trackdamage.vehicle.model.VehicleModel` of a validated vehicle parameter set.

    Parameters
    ----------
    params : dict
        As :func:`trackdamage.params.load_vehicle` returns it (SI units); its ``topology`` entry picks the builder
        (absent: :data:`DEFAULT_TOPOLOGY`).
    lateral : bool
        True: the lateral model's bodies and elements (engine II); False: the vertical-longitudinal ones (engine I).

    Raises
    ------
    InputError
        Unknown topology, or a builder that does not return a VehicleModel.
    """
    if not isinstance(params, dict):
        raise InputError(f"vehicle parameters must be a dict, got {type(params).__name__}")
    name = params.get("topology", DEFAULT_TOPOLOGY)
    builder, _ = _entry(name)
    vm = builder(params, bool(lateral))
    if not isinstance(vm, VehicleModel):
        raise InputError(f"vehicle topology {name!r}: its builder returned {type(vm).__name__}, not a VehicleModel")
    return vm
