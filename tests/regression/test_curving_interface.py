"""The track layout interface proved on curves (issue 11: "the full model's equations must allow curvature and cant").

Building curved layouts (clothoids, cant ramps, the CLI) is a later step; here a layout written in the test, a
transition into a constant curve, checks the full model's curving terms (module docstring of
:mod:`trackdamage.solver.variants.full`) against two closed forms:

* **force balance**: in steady curving the lateral forces of all wheels on the rails balance the vehicle's
  uncompensated inertial load, sum_w F_rail,y = M (g sin c - V^2 kappa cos c) (Newton's second law in the
  track-following frame; Knothe & Stichel, *Rail Vehicle Dynamics*, 2017, ch. 7), and vanish at the balance speed;
* **pure rolling**: a free wheelset at the balance cant (no net lateral load) runs at the lateral offset where the
  rolling radii match the path lengths of the two wheels, r_R (1 - kappa e_L) = r_L (1 + kappa e_R) (e the contact
  levers from the table; Wickens, *Fundamentals of Rail Vehicle Dynamics*, 2003, ch. 4; for small offsets
  y0 = r0 e0 kappa / lambda). Without the V kappa yaw-rate term in the creepages the offset would be zero.

And the straight layout is unchanged (the golden runs, tests/regression/test_golden_runs.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from trackdamage import RunConfig
from trackdamage.contact.hertz import shear_modulus
from trackdamage.contact.tables import LEVER, RADIUS, contact_table
from trackdamage.simulation import Simulation
from trackdamage.solver import build_model, integrate, static_equilibrium
from trackdamage.solver.system import Body, ForceElement
from trackdamage.solver.variants import WheelSpec, get_variant
from trackdamage.solver.variants.full import set_body_table, set_contact_table
from trackdamage.solver.variants.full_diagnostics import set_plain_running
from trackdamage.track.layout import TrackLayout
from trackdamage.vehicle import vehicle_mass

G = 9.81
RAIL_DISTANCE = 1.5  # m, EN 13803: cant height over 1500 mm for standard gauge


class TransitionIntoCurve(TrackLayout):
    """Tangent up to ``s1``, a clothoid with a linear cant ramp to ``s2``, then a curve of radius ``radius`` (m, + to
    the left) and cant ``cant_mm``."""

    def __init__(self, radius: float, cant_mm: float, s1: float, s2: float):
        self.kappa, self.cant0, self.s1, self.s2 = 1.0 / radius, math.asin(cant_mm * 1e-3 / RAIL_DISTANCE), s1, s2

    def _ramp(self, s):
        return np.clip((np.asarray(s, dtype=float) - self.s1) / (self.s2 - self.s1), 0.0, 1.0)

    def curvature(self, s):
        return self.kappa * self._ramp(s)

    def cant(self, s):
        return self.cant0 * self._ramp(s)


def _steady_rail_force(radius: float, cant_mm: float, speed_kmh: float):
    """Mean over the last 20 m of the steady curve of the lateral force of all wheels on the rails (N, + left), and
    the expected M (g sin c - V^2 kappa cos c)."""
    cfg = RunConfig(speed_kmh=speed_kmh, distance_m=75.0, irregularity="none")
    layout = TransitionIntoCurve(radius, cant_mm, 8.0, 38.0)
    sim = Simulation(cfg, layout=layout)
    res = sim.run()
    h = res.histories
    sig = np.array([1.0 if w.side > 0 else -1.0 for w in sim.model.wheels])
    steady = h.t_full * sim.speed > cfg.distance_m - 20.0
    f_rail = (h.recorded("Y")[steady] * sig[None, :]).sum(axis=1).mean()
    V = sim.speed
    expected = vehicle_mass(sim.vehicle) * (G * math.sin(layout.cant0) - V * V * layout.kappa * math.cos(layout.cant0))
    return f_rail, expected, res.summary


def test_steady_curving_lateral_forces_balance_the_uncompensated_load():
    f_rail, expected, s = _steady_rail_force(600.0, 0.0, 60.0)
    assert expected < -30e3  # 60 km/h on R = 600 m without cant: ~ 40 kN toward the outside of the curve
    assert f_rail == pytest.approx(expected, rel=0.03)
    assert s["Y_over_Q_2m"] < 0.8


def test_at_the_balance_speed_the_lateral_forces_vanish():
    radius, cant_mm = 600.0, 80.0
    v_bal = math.sqrt(G * math.tan(math.asin(cant_mm * 1e-3 / RAIL_DISTANCE)) * radius) * 3.6
    f_rail, expected, _ = _steady_rail_force(radius, cant_mm, v_bal)
    assert abs(expected) < 1.0  # the closed form: zero
    f_deficient, expected_deficient, _ = _steady_rail_force(radius, cant_mm, v_bal + 25.0)
    assert abs(f_rail) < 0.03 * abs(expected_deficient)  # zero to within 3 % of the load 25 km/h faster
    assert f_deficient == pytest.approx(expected_deficient, rel=0.05)


def _free_wheelset_in_curve(radius: float, speed: float, distance: float):
    """A free wheelset (12 t, lateral and yaw dampers to the track frame, which leave its steady state alone) on stiff
    rails through a transition into a curve at the balance cant: (offset of its centre over the last 20 m (m), table,
    kappa)."""
    R0, m = 0.625, 12e3
    bodies = [Body("ws", "wheelset", m, (0.0, 0.0, R0), ("x", "y", "z", "roll", "yaw", "spin"),
                   {"roll": 2064.0, "yaw": 2064.0, "spin": 573.0})]
    el = [ForceElement("dy", "test", "y", None, (0.0, 0.0, R0), "ws", (0.0, 0.0, R0), 0.0, 4.0e5),
          ForceElement("dyawL", "test", "x", None, (0.0, 1.0, R0), "ws", (0.0, 1.0, R0), 0.0, 2.0e5),
          ForceElement("dyawR", "test", "x", None, (0.0, -1.0, R0), "ws", (0.0, -1.0, R0), 0.0, 2.0e5)]
    for s, sy in (("L", 1.0), ("R", -1.0)):
        bodies.append(Body(f"rail{s}", "rail", 165.0, (0.0, sy * 0.75, 0.0), ("y", "z")))
        for ax in ("y", "z"):
            el.append(ForceElement(f"r{ax}{s}", "rail", ax, None, (0.0, sy * 0.75, 0.0), f"rail{s}",
                                   (0.0, sy * 0.75, 0.0), 2.0e9, 2.0e5))
    model = build_model(get_variant("full"), bodies, el, [WheelSpec("L", "ws", "railL", 1.0, 0.75, 0.0),
                                                          WheelSpec("R", "ws", "railR", -1.0, -0.75, 0.0)])
    tab = contact_table("S1002", "60E2", 1 / 40, 1.435, 1.360, R0)
    set_contact_table(model, tab)
    set_plain_running(model, speed, R0, 0.35, shear_modulus(2.1e11, 0.28), fastsim_cells=8)
    model.set(GRAVITY=G)
    set_body_table(model, 0.0)
    kappa = 1.0 / radius
    cant = math.atan(speed * speed * kappa / G)  # the balance cant
    layout = TransitionIntoCurve(radius, RAIL_DISTANCE * math.sin(cant) * 1e3, 2.0, 22.0).tables(distance + 5.0, 0.05)
    q0 = static_equilibrium(model)
    model.set_layout(layout.s0, layout.ds, layout.rows, 0.0, 0.0)
    labels = model.dofmap.labels()
    v0 = np.zeros_like(q0)
    v0[labels.index("ws.spin")] = speed / tab.at(0, RADIUS, 0.0) - speed / R0
    dt = 1e-4
    h = integrate(model, q0, v0, int(distance / speed / dt), dt, out_every=10)
    steady = h.t * speed > distance - 20.0
    y = h.q[steady, labels.index("ws.y")] - q0[labels.index("ws.y")]
    return float(np.mean(y)), float(np.ptp(y)), tab, kappa


def _pure_rolling_offset(tab, kappa: float) -> float:
    """The offset y (m, + left) at which both wheels roll without longitudinal creep in the curve: the left wheel's
    table shift is +y, the right's -y; r_R (1 - kappa e_L) = r_L (1 + kappa e_R)."""
    def f(y):
        rL, rR = tab.at(0, RADIUS, y), tab.at(0, RADIUS, -y)
        eL, eR = tab.at(0, LEVER, y), tab.at(0, LEVER, -y)
        return rR * (1.0 - kappa * eL) - rL * (1.0 + kappa * eR)
    return brentq(f, -8e-3, 8e-3)


@pytest.mark.parametrize("radius", [3000.0, 6000.0])
def test_a_free_wheelset_curves_at_its_pure_rolling_offset(radius):
    """Measured: -2.30 mm against -2.40 mm of pure rolling at R = 3000 m (4 %: spin and the gravitational stiffness
    shift the balance slightly). Tighter curves put the offset beyond 3 mm, where this free wheelset's kinematic
    oscillation grows on S1002/60E2 (no steady state to compare)."""
    y, wobble, tab, kappa = _free_wheelset_in_curve(radius, speed=8.0, distance=120.0)
    y_pure = _pure_rolling_offset(tab, kappa)
    assert y_pure < -0.5e-3  # toward the outer (right) rail, by a measurable amount
    assert wobble < 0.2 * abs(y_pure)  # steady (the kinematic oscillation decays slowly)
    assert y == pytest.approx(y_pure, rel=0.1)
