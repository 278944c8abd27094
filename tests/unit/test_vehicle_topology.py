"""Vehicles as registered topologies: the Bo-Bo's VehicleModel is build_bobo's data plus what simulation.py derived
from it by hand; the two-axle wagon's counts, loads, masses and elements; the registry's refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest

from trackdamage.errors import InputError
from trackdamage.params import load_vehicle
from trackdamage.solver.system import DofMap, pack_elements, stiffness_matrix
from trackdamage.vehicle import (
    VehicleModel,
    WheelDef,
    assemble_vehicle,
    build_bobo,
    register_vehicle_topology,
    topology_schema,
    unsprung_motor_fraction,
    vehicle_mass,
    vehicle_topologies,
)
from trackdamage.vehicle import registry
from trackdamage.vehicle.two_axle import build_two_axle

G = 9.81


@pytest.fixture(scope="module")
def bobo_params():
    return load_vehicle("ye2021_bobo_locomotive")


@pytest.fixture(scope="module")
def wagon_params():
    return load_vehicle("example_two_axle_wagon")


def test_shipped_topologies_are_registered(bobo_params, wagon_params):
    assert {"bobo", "two_axle"} <= set(vehicle_topologies())
    assert bobo_params["topology"] == "bobo" and wagon_params["topology"] == "two_axle"
    assert "bogie" in topology_schema("bobo") and "bogie" not in topology_schema("two_axle")


@pytest.mark.parametrize("lateral", [False, True])
def test_bobo_model_is_build_bobo_unchanged(bobo_params, lateral):
    """Same bodies, elements and wheels, in the same order and with the same values, as build_bobo."""
    vm = assemble_vehicle(bobo_params, lateral)
    bodies, elements, wheels = build_bobo(bobo_params, lateral)
    assert vm.bodies == bodies and vm.elements == elements and vm.wheels == wheels


def test_bobo_topology_is_what_simulation_hard_codes(bobo_params):
    """The values simulation.py derives by hand today (static load mass g / 8, unsprung mass, drive torques by
    bogie, healthy wheel by index parity, the stability study's body list), bit for bit."""
    def _drive_torques(vehicle):  # simulation.py's former hard-coded rule (before the vehicle registry)
        T = vehicle["drive"]["torque"]
        torques = {}
        if T != 0.0:
            for i in range(4):
                torques[f"wheelset{i + 1}"] = T
                torques[f"wheelset{i + 1}:reaction"] = f"bogie{1 if i < 2 else 2}"
        return torques

    p = bobo_params
    vm = assemble_vehicle(p, lateral=True)
    assert vm.static_wheel_load(G) == vehicle_mass(p) * G / 8.0  # exact: the engine's nominal contact uses it
    assert vm.mass == vehicle_mass(p)
    assert vm.unsprung_mass_per_wheel == 0.5 * (p["wheelset"]["mass"] + unsprung_motor_fraction(p) * p["motor"]["mass"])
    assert vm.wheel_radius == p["wheelset"]["wheel_radius"] and vm.gauge == p["wheelset"]["gauge"]
    for T in (0.0, 12.5e3, -3e3):
        assert vm.drive_torques(T) == _drive_torques(dict(p, drive={"torque": T}))
        assert list(vm.drive_torques(T)) == list(_drive_torques(dict(p, drive={"torque": T})))  # same key order
    assert [vm.other_wheel(w) for w in range(8)] == [w + 1 if w % 2 == 0 else w - 1 for w in range(8)]
    assert vm.lateral_bodies == ("carbody", "bogie1", "bogie2", "wheelset1", "wheelset2", "wheelset3", "wheelset4")
    assert vm.wheelset_names == tuple(f"wheelset{i}" for i in range(1, 5))
    assert vm.wheelset_of_wheel == (0, 0, 1, 1, 2, 2, 3, 3) and vm.wheel_pairs == ((0, 1), (2, 3), (4, 5), (6, 7))
    assert vm.bogie_of_wheelset == ("bogie1", "bogie1", "bogie2", "bogie2")
    assert vm.wheelset_x == [w.x for w in vm.wheels[::2]]


@pytest.mark.parametrize("lateral", [False, True])
def test_two_axle_counts_and_names(wagon_params, lateral):
    vm = assemble_vehicle(wagon_params, lateral)
    assert vm.topology == "two_axle"
    assert [b.name for b in vm.bodies] == ["carbody", "wheelset1", "wheelset2"]
    assert vm.wheel_names == ("1L", "1R", "2L", "2R") and vm.wheel_pairs == ((0, 1), (2, 3))
    assert vm.wheelset_names == ("wheelset1", "wheelset2") and vm.bogie_of_wheelset == ("carbody", "carbody")
    assert len(vm.elements) == (12 if lateral else 8)  # 4 axleboxes x (z, x[, y])
    assert vm.lateral_bodies == ("carbody", "wheelset1", "wheelset2")
    x1, x2 = vm.wheelset_x
    assert x1 == pytest.approx(-x2) and x1 - x2 == pytest.approx(wagon_params["carbody"]["wheel_base"]) and x1 > 0
    for b in vm.bodies:
        assert ("y" in b.dofs and "yaw" in b.dofs) == lateral
    assert vm.drive_torques(0.0) == {}
    assert vm.drive_torques(-2e3) == {"wheelset1": -2e3, "wheelset1:reaction": "carbody",
                                      "wheelset2": -2e3, "wheelset2:reaction": "carbody"}


def test_two_axle_loads_and_masses(wagon_params):
    vm = assemble_vehicle(wagon_params, lateral=True)
    assert all(b.mass > 0 for b in vm.bodies) and vm.unsprung_mass_per_wheel > 0
    assert vm.mass == pytest.approx(sum(b.mass for b in vm.bodies))
    # the static wheel loads sum to the weight; 22.5 t per axle (EN 15528 category D)
    assert vm.static_wheel_load(G) * vm.n_wheels == pytest.approx(vm.mass * G)
    assert 2 * vm.static_wheel_load(G) / G == pytest.approx(22.5e3)
    assert vm.unsprung_mass_per_wheel == 0.5 * wagon_params["wheelset"]["mass"]
    # static deflection of the leaf springs under the carbody: plausible for a laden freight wagon (30-90 mm)
    per_box = wagon_params["carbody"]["mass"] * G / 4
    assert 0.03 < per_box / wagon_params["primary"]["stiffness_z"] < 0.09


def test_two_axle_elements_connect_wheelsets_to_the_carbody_sanely(wagon_params):
    vm = assemble_vehicle(wagon_params, lateral=True)
    pr, R0 = wagon_params["primary"], vm.wheel_radius
    for e in vm.elements:
        assert e.body_a in vm.wheelset_names and e.body_b == "carbody" and e.point_a == e.point_b
        assert e.axis in ("x", "y", "z") and e.stiffness > 0 and e.damping >= 0
        x, y, z = e.point_a
        assert abs(abs(y) - pr["lateral_position"]) < 1e-12
        assert z == (R0 if e.axis == "z" else pr["height"])
        assert (y > 0) == e.name.endswith("L")
    # the stiffness matrix by hand: carbody bounce on 4 springs; wheelset roll on its 2 springs at +-b and its 2
    # lateral links at h - R0 above the axle; carbody yaw from the longitudinal guides at +-b and the lateral ones at
    # +-wheel_base/2
    dm = DofMap(vm.bodies)
    Km = stiffness_matrix(pack_elements(dm, vm.elements), dm.ndof)
    kz, kx, ky, b = pr["stiffness_z"], pr["stiffness_x"], pr["stiffness_y"], pr["lateral_position"]
    a = 0.5 * wagon_params["carbody"]["wheel_base"]
    ii = dm.index
    assert Km[ii("carbody", "z"), ii("carbody", "z")] == pytest.approx(4 * kz)
    h = pr["height"] - R0
    assert Km[ii("wheelset1", "roll"), ii("wheelset1", "roll")] == pytest.approx(2 * kz * b**2 + 2 * ky * h**2)
    assert Km[ii("carbody", "yaw"), ii("carbody", "yaw")] == pytest.approx(4 * kx * b**2 + 4 * ky * a**2)
    assert Km[ii("carbody", "z"), ii("wheelset1", "z")] == pytest.approx(-2 * kz)  # coupled through its springs
    assert not Km[ii("wheelset1", "spin")].any()  # no suspension acts on the spin
    assert np.allclose(Km, Km.T)


def test_unknown_topology_and_bad_registration(wagon_params, tmp_path):
    with pytest.raises(InputError, match="unknown vehicle topology 'nope'"):
        assemble_vehicle(dict(wagon_params, topology="nope"))
    f = tmp_path / "v.toml"
    f.write_text('topology = "nope"\n')
    with pytest.raises(InputError, match="v.toml: unknown vehicle topology 'nope'"):
        load_vehicle(f)
    with pytest.raises(InputError, match="already registered"):
        register_vehicle_topology("two_axle", lambda p, lat: None, topology_schema("two_axle"))
    with pytest.raises(InputError, match="builder must be callable"):
        register_vehicle_topology("x", 3, {"a": {"b": "pos"}})
    with pytest.raises(InputError, match="schema"):
        register_vehicle_topology("x", build_two_axle, {})


def test_a_wagon_file_is_checked_against_its_own_schema(tmp_path):
    from trackdamage.params import __file__ as params_init

    text = (__import__("pathlib").Path(params_init).parent / "example_two_axle_wagon.toml").read_text()
    f = tmp_path / "w.toml"
    f.write_text(text.replace("wheel_base = 9.0", ""))
    with pytest.raises(InputError, match=r"missing key 'wheel_base' in \[carbody\]"):
        load_vehicle(f)
    f.write_text(text.replace('topology = "two_axle"', 'topology = "bobo"'))
    with pytest.raises(InputError, match=r"missing section|unknown key"):
        load_vehicle(f)  # a wagon's sections are no Bo-Bo
    f.write_text(text.replace('topology = "two_axle"', "topology = 3"))
    with pytest.raises(InputError, match="topology must be a non-empty string"):
        load_vehicle(f)


def test_a_user_topology_registers_and_assembles(monkeypatch, wagon_params):
    """A new topology is a builder plus a registration; the builder's result must be a VehicleModel."""
    monkeypatch.setattr(registry, "_REGISTRY", dict(registry._REGISTRY))  # leave the real registry untouched

    def heavy(p, lateral):
        vm = build_two_axle(p, lateral)
        return VehicleModel.from_parts("heavy", vm.bodies, vm.elements, vm.wheels,
                                       reaction_body={"wheelset1": None, "wheelset2": None}, mass=2 * vm.mass,
                                       unsprung_mass_per_wheel=vm.unsprung_mass_per_wheel,
                                       wheel_radius=vm.wheel_radius, gauge=vm.gauge)

    register_vehicle_topology("heavy", heavy, topology_schema("two_axle"))
    vm = assemble_vehicle(dict(wagon_params, topology="heavy"))
    assert vm.topology == "heavy" and vm.static_wheel_load(G) == pytest.approx(2 * 45e3 * G / 4)
    assert vm.drive_torques(1.0) == {"wheelset1": 1.0, "wheelset2": 1.0}  # no reaction body: no ":reaction" key
    register_vehicle_topology("broken", lambda p, lat: tuple(build_two_axle(p, lat).bodies), topology_schema("two_axle"))
    with pytest.raises(InputError, match="not a VehicleModel"):
        assemble_vehicle(dict(wagon_params, topology="broken"))


def test_from_parts_refuses_an_inconsistent_topology(wagon_params):
    vm = assemble_vehicle(wagon_params)
    kw = dict(reaction_body={}, mass=1.0, unsprung_mass_per_wheel=1.0, wheel_radius=0.46, gauge=1.435)
    with pytest.raises(InputError, match="wheelset wheelset2 needs one L and one R wheel, got 1 L and 0 R"):
        VehicleModel.from_parts("t", vm.bodies, vm.elements, vm.wheels[:3], **kw)
    ghost = WheelDef("3L", "wheelset3", 3, "L", 0.75, -9.0)
    with pytest.raises(InputError, match="unknown body 'wheelset3'"):
        VehicleModel.from_parts("t", vm.bodies, vm.elements, vm.wheels + [ghost], **kw)
    with pytest.raises(InputError, match="mass must be > 0"):
        VehicleModel.from_parts("t", vm.bodies, vm.elements, vm.wheels, **dict(kw, mass=0.0))
    with pytest.raises(InputError, match="reacted by unknown body 'bogie1'"):
        VehicleModel.from_parts("t", vm.bodies, vm.elements, vm.wheels, **dict(kw, reaction_body={"wheelset1": "bogie1"}))
    with pytest.raises(InputError, match="wheel index"):
        vm.other_wheel(4)
    assert math.isfinite(vm.static_wheel_load(G))
