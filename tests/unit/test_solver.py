"""Solver: DOF-map kinematics, element packing, RK4 accuracy/order, static equilibrium, divergence, pure-Python twin."""

from __future__ import annotations

import math

import numpy as np
import pytest

from trackdamage.errors import SimulationError
from trackdamage.solver import build_model, integrate, static_equilibrium
from trackdamage.solver.reference import pure_python_kernel
from trackdamage.solver.variants import WheelSpec, get_variant
from trackdamage.solver.system import Body, DofMap, ForceElement, pack_elements, stiffness_matrix


def _oscillator(m=100.0, k=1.0e6, c=0.0, bump_clear=0.0, bump_k=0.0):
    body = Body("mass", "test", m, (0.0, 0.0, 1.0), ("z",))
    spring = ForceElement("spring", "test", "z", None, (0, 0, 1.0), "mass", (0, 0, 1.0), k, c, bump_clear, bump_k)
    model = build_model(get_variant("vertical"), [body], [spring], [], gravity=9.81)
    return model


def test_point_kinematics_signs():
    """Small-rotation kinematics u = t + omega x r with x forward, y left, z up (module conventions)."""
    b = Body("b", "test", 1.0, (0.0, 0.0, 1.0), ("x", "y", "z", "roll", "pitch", "yaw"),
             {"roll": 1, "pitch": 1, "yaw": 1})
    dm = DofMap([b])
    ix, iy, iz, ir, ip, iw = (dm.index("b", d) for d in ("x", "y", "z", "roll", "pitch", "yaw"))
    # a point 2 m ahead and 0.5 m to the left, 0.3 m above the CoG
    pt = (2.0, 0.5, 1.3)
    cz = dict(dm.point_coefficients("b", pt, "z"))
    cx = dict(dm.point_coefficients("b", pt, "x"))
    cy = dict(dm.point_coefficients("b", pt, "y"))
    omega = np.array([0.01, 0.02, 0.03])  # roll, pitch, yaw
    r = np.array([2.0, 0.5, 0.3])
    u = np.cross(omega, r)  # exact small-rotation displacement
    assert cz[iz] == 1 and cz[ir] * 0.01 + cz[ip] * 0.02 == pytest.approx(u[2])
    assert cx[ix] == 1 and cx[ip] * 0.02 + cx[iw] * 0.03 == pytest.approx(u[0])
    assert cy[iy] == 1 and cy[iw] * 0.03 + cy[ir] * 0.01 == pytest.approx(u[1])
    assert dm.index("b", "spin") == -1


def test_stiffness_matrix_two_springs_in_series():
    """K of ground-spring-mass-spring-mass equals the textbook tridiagonal matrix."""
    b1 = Body("m1", "t", 1.0, (0, 0, 0), ("z",))
    b2 = Body("m2", "t", 1.0, (0, 0, 1), ("z",))
    e = [ForceElement("k1", "t", "z", None, (0, 0, 0), "m1", (0, 0, 0), 3.0),
         ForceElement("k2", "t", "z", "m1", (0, 0, 0), "m2", (0, 0, 0), 5.0)]
    dm = DofMap([b1, b2])
    Km = stiffness_matrix(pack_elements(dm, e), dm.ndof)
    np.testing.assert_allclose(Km, [[8.0, -5.0], [-5.0, 5.0]])


def test_static_equilibrium_mass_on_spring():
    m, k = 100.0, 1.0e6
    model = _oscillator(m, k)
    q = static_equilibrium(model)
    assert q[0] == pytest.approx(-m * 9.81 / k, rel=1e-9)


def test_rk4_free_vibration_period_and_fourth_order():
    """Undamped oscillator vs the exact solution z(t) = z_s + A cos(w t); RK4 error falls ~16x per dt halving."""
    m, k = 100.0, 1.0e6
    w = math.sqrt(k / m)
    errs = []
    for dt in (2.0e-4, 1.0e-4):
        model = _oscillator(m, k)
        zs = static_equilibrium(model)[0]
        n = int(round(0.05 / dt))
        h = integrate(model, np.array([zs + 1e-3]), np.zeros(1), n, dt)
        exact = zs + 1e-3 * np.cos(w * h.t)
        errs.append(np.max(np.abs(h.q[:, 0] - exact)))
    assert errs[0] < 1e-6 * 1e-3 * 100  # < 1e-7 m at 31 steps per period
    assert 12.0 < errs[0] / errs[1] < 20.0


def test_damped_oscillator_decay():
    """Logarithmic decrement of a damped oscillator equals the analytic exp(-zeta w_n t)."""
    m, k, zeta = 100.0, 1.0e6, 0.05
    c = 2 * zeta * math.sqrt(k * m)
    model = _oscillator(m, k, c)
    zs = static_equilibrium(model)[0]
    dt = 5e-5
    h = integrate(model, np.array([zs + 1e-3]), np.zeros(1), 4000, dt)
    wn = math.sqrt(k / m)
    wd = wn * math.sqrt(1 - zeta**2)
    t = h.t
    exact = zs + 1e-3 * np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * t))
    np.testing.assert_allclose(h.q[:, 0], exact, atol=1e-9)


def test_bump_stop_engages_beyond_clearance():
    """A 1 mm clearance bump stop: static point unchanged; a large push meets the extra stiffness."""
    m, k = 100.0, 1.0e6
    free = _oscillator(m, k)
    bumped = _oscillator(m, k, 0.0, 1e-3, 9.0e6)
    zs = static_equilibrium(bumped)[0]
    assert zs == pytest.approx(static_equilibrium(free)[0])
    # from static with an upward velocity of 1 m/s: free amplitude 1/w = 10 mm; with bump the excursion is smaller
    dt = 2e-5
    hf = integrate(free, np.array([zs]), np.array([1.0]), 2000, dt)
    hb = integrate(bumped, np.array([zs]), np.array([1.0]), 2000, dt)
    amp_f = np.max(hf.q[:, 0] - zs)
    amp_b = np.max(hb.q[:, 0] - zs)
    assert amp_f == pytest.approx(1.0 / math.sqrt(k / m), rel=1e-4)
    # energy: 0.5 m v^2 = 0.5 k A^2 + 0.5 kb (A - c)^2  ->  A solves a quadratic
    kb, cl = 9.0e6, 1e-3
    a2, a1, a0 = 0.5 * (k + kb), -kb * cl, 0.5 * kb * cl**2 - 0.5 * m * 1.0
    A = (-a1 + math.sqrt(a1 * a1 - 4 * a2 * a0)) / (2 * a2)
    assert amp_b == pytest.approx(A, rel=1e-3)


def test_divergence_raises_simulation_error_with_time():
    """dt far beyond RK4's stability limit (w dt = 10 > 2.8) blows up: SimulationError naming the time."""
    model = _oscillator(100.0, 1.0e6)
    with pytest.raises(SimulationError, match=r"diverged at t = .* s: the state became NaN"):
        integrate(model, np.array([1e-3]), np.zeros(1), 100000, 0.1)


def test_pure_python_twin_is_the_same_source():
    """The stepper and the variant kernel run as plain Python give the compiled result to round-off."""
    from trackdamage.solver import stepper
    from trackdamage.solver.variants import vertical

    ps, pk = pure_python_kernel("stepper"), pure_python_kernel("vertical")
    assert ps.PURE is True and pk.PURE is True and stepper.PURE is False and vertical.PURE is False
    assert pk.NP == vertical.NP and pk.NI == vertical.NI
    model = _oscillator(100.0, 1.0e6, 50.0)
    zs = static_equilibrium(model)[0]
    h1 = integrate(model, np.array([zs + 1e-3]), np.zeros(1), 300, 1e-4)
    h2 = integrate(model, np.array([zs + 1e-3]), np.zeros(1), 300, 1e-4, pure_python=True)
    np.testing.assert_allclose(h1.q, h2.q, rtol=0, atol=1e-15)


def test_builder_names_the_missing_dof():
    """The one builder fills each wheel's DOF columns from the variant's declaration; -1 for an optional DOF a body
    lacks; SimulationError naming a missing required one."""
    from trackdamage.errors import SimulationError

    ws = Body("ws", "wheelset", 1.0, (0, 0, 0.5), ("x", "y", "z", "roll", "yaw", "spin"),
              {"roll": 1.0, "yaw": 1.0, "spin": 1.0})
    rail = Body("rail", "rail", 1.0, (0, 0.75, 0), ("y", "z"))
    wheel = WheelSpec("1L", "ws", "rail", 1.0, 0.75, 0.0)
    m = build_model(get_variant("full"), [ws, rail], [], [wheel])
    assert m.wheel_int(0, "RAILROLL") == -1 and m.wheel_int(0, "RAILZ") == m.dofmap.index("rail", "z")
    assert m.wheel_float(0, "SIGMA") == 1.0
    with pytest.raises(SimulationError, match="wheel 1L: its wheelset 'ws' lacks the 'spin' DOF"):
        build_model(get_variant("full"), [Body("ws", "wheelset", 1.0, (0, 0, 0.5), ("x", "y", "z", "roll", "yaw"),
                                              {"roll": 1.0, "yaw": 1.0}), rail], [], [wheel])
