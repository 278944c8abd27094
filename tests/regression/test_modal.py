"""Linear modal analysis of engine II (:mod:`trackdamage.analysis.modal`) against independent references.

* Klingel: a free wheelset rolling slowly, its roll held (so that the lateral shift of both contacts is the
  wheelset's, s = +-y), has the kinematic natural frequency f = V/(2 pi) sqrt(lambda / (r0 e0)) (Klingel 1883;
  Wickens, *Fundamentals of Rail Vehicle Dynamics*, 2003, sec. 2.2) with lambda the conicity of the same contact
  table, d r/d s at the equilibrium, r0 its rolling radius and e0 its lever. At small V the creep forces (~1/V)
  enforce the rolling constraints; the lateral gravitational stiffness k_g then only adds damping: the two constraint
  equations give s^2 + V k_g/(2 f22) s + V^2 lambda/(r0 e0) = 0, whose |root| is exactly Klingel's circular
  frequency, so |lambda_eig| / 2 pi is compared (inertia corrections are O(V^2)). Klingel's kinematics have no spin
  moment, so C33 = 0 here (measured: 0.02 % and 0.007 % off on 60E2 and 60E1; with Kalker's C33 the spin moment's
  variation with the contact position adds a yaw stiffness and the frequency is 0.18 % and 0.57 % lower).
* Secondary suspension: the carbody on the secondary springs and dampers with the bogies (and everything else)
  held: bounce and yaw are single-DOF (front/rear and left/right symmetry), pitch couples with x and lateral with
  roll through the spring, rod and damper heights. The reference is the textbook rigid-body model (e.g. Iwnicki
  (ed.), *Handbook of Railway Vehicle Dynamics*, 2006, ch. 6) written out here from the parameter file's values
  and the element layout documented in :mod:`trackdamage.vehicle.bobo`, not from the engine's assembly.
* Conservativeness: without creep, the stiffness of the contact (Hertz, gravitational/geometric terms, from the
  kernel's Jacobian) is symmetric (a potential); the creep forces are not (circulatory terms, the cause of hunting).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

from trackdamage.contact.tables import LEVER, RADIUS
from trackdamage.params import load_vehicle
from trackdamage.analysis.modal import ModalModel, eigenmodes, linearise
from trackdamage.solver import static_equilibrium
from trackdamage.solver.system import stiffness_matrix

from test_engine2_kinematic import R0, _free_wheelset_model


@pytest.fixture(scope="module")
def full_model():
    return ModalModel()


@pytest.mark.parametrize("rail", ["60E2", "60E1"])
def test_free_wheelset_kinematic_frequency_is_klingel_for_the_table_conicity(rail):
    V = 1.0
    model, tab = _free_wheelset_model(rail, V)
    q0 = static_equilibrium(model)
    r_static = tab.at(0, RADIUS, 0.0)
    lin = linearise(model, q0, V, V / r_static - V / R0, c33=0.0).clamped(["ws.roll"])
    s0 = lin.shift[0]                         # equilibrium shift (rail deflection, about a micrometre)
    r0, e0 = tab.at(0, RADIUS, s0), tab.at(0, LEVER, s0)
    h = 1e-7
    conicity = (tab.at(0, RADIUS, s0 + h) - tab.at(0, RADIUS, s0 - h)) / (2 * h)
    modes = [m for m in eigenmodes(lin, 10 * V).modes if m.body == "ws"]
    assert len(modes) == 1 and modes[0].kind in ("lateral", "yaw"), modes
    f_klingel = V / (2 * math.pi) * math.sqrt(conicity / (r0 * e0))
    assert abs(modes[0].eigenvalue) / (2 * math.pi) == pytest.approx(f_klingel, rel=1e-3)
    assert 0.0 < modes[0].damping_ratio < 0.3      # the gravitational stiffness damps it at low speed


def _quadratic_roots(M, C, K):
    """Roots with Im > 0 of det(lambda^2 M + lambda C + K) = 0 (companion form)."""
    n = len(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam = scipy.linalg.eigvals(A)
    return sorted(lam[lam.imag > 0], key=lambda z: z.imag)


def _carbody_reference(p):
    """(bounce, yaw, [x-pitch], [lateral-roll]) roots of the carbody on the secondary suspension, bogies fixed."""
    cb, se, bg = p["carbody"], p["secondary"], p["bogie"]
    m, hc = cb["mass"], cb["cg_height"]
    n, xb, yb = se["springs_per_side"], 0.5 * bg["pivot_distance"], se["lateral_position"]
    xs = [sb * xb + (k - 0.5 * (n - 1)) * se["spring_spacing"] for sb in (1, -1) for k in range(n)]  # per side
    ns = 2 * len(xs)                                         # springs in all
    dh, dr, dd = se["height"] - hc, se["traction_rod_height"] - hc, se["lateral_damper_height"] - hc
    kz, kx, ky = se["stiffness_z"], se["stiffness_x"], se["stiffness_y"]
    cz, cx, ktr, ctr = se["damping_z"], se["damping_x"] / n, se["traction_rod_stiffness"], se["traction_rod_damping"]
    cy, xd = se["lateral_damping"], [sb * xb + sd * se["lateral_damper_offset"] for sb in (1, -1) for sd in (1, -1)]
    sx2 = 2 * sum(x * x for x in xs)                         # sum of x^2 over all springs
    # bounce: every vertical spring, one vertical damper per bogie side
    bounce = _quadratic_roots(np.array([[m]]), np.array([[4 * cz]]), np.array([[ns * kz]]))
    # yaw: lateral springs at x_i, longitudinal springs/dampers at +-yb, lateral dampers at x_d
    yaw = _quadratic_roots(np.array([[cb["yaw_inertia"]]]),
                           np.array([[cy * sum(x * x for x in xd) + ns * cx * yb * yb]]),
                           np.array([[ky * sx2 + ns * kx * yb * yb]]))
    # x and pitch: u_x = x + pitch dh (springs), + pitch dr (rods); u_z = z - pitch x
    Kxp = np.array([[ns * kx + 2 * ktr, ns * kx * dh + 2 * ktr * dr],
                    [ns * kx * dh + 2 * ktr * dr, kz * sx2 + ns * kx * dh * dh + 2 * ktr * dr * dr]])
    Cxp = np.array([[ns * cx + 2 * ctr, ns * cx * dh + 2 * ctr * dr],
                    [ns * cx * dh + 2 * ctr * dr, 4 * cz * xb * xb + ns * cx * dh * dh + 2 * ctr * dr * dr]])
    xpitch = _quadratic_roots(np.diag([m, cb["pitch_inertia"]]), Cxp, Kxp)
    # lateral and roll: u_y = y - roll dh (springs), - roll dd (dampers); u_z = z + roll y
    Kyr = np.array([[ns * ky, -ns * ky * dh], [-ns * ky * dh, ns * kz * yb * yb + ns * ky * dh * dh]])
    Cyr = np.array([[4 * cy, -4 * cy * dd], [-4 * cy * dd, 4 * cz * yb * yb + 4 * cy * dd * dd]])
    latroll = _quadratic_roots(np.diag([m, cb["roll_inertia"]]), Cyr, Kyr)
    return bounce + yaw + xpitch + latroll


def test_carbody_on_the_secondary_suspension_matches_the_rigid_body_model(full_model):
    lin = full_model.linear_model(90.0, creep=False)
    held = sorted(set(lin.bodies) - {"carbody"})
    got = sorted((m.eigenvalue for m in eigenmodes(lin.clamped(held)).modes), key=lambda z: z.imag)
    ref = sorted(_carbody_reference(load_vehicle(full_model.simulation.config.vehicle)), key=lambda z: z.imag)
    assert len(got) == len(ref) == 6
    for g, r in zip(got, ref):
        assert g.real == pytest.approx(r.real, rel=1e-6) and g.imag == pytest.approx(r.imag, rel=1e-6)


def test_contact_stiffness_is_symmetric_without_creep_and_creep_is_circulatory(full_model):
    no_creep = full_model.linear_model(90.0, creep=False)
    Kc = no_creep.K - stiffness_matrix(full_model.model.elements, full_model.model.ndof)  # the contact's part
    assert np.linalg.norm(Kc) > 0.0
    assert np.linalg.norm(Kc - Kc.T) / np.linalg.norm(Kc) < 1e-3
    K_creep = full_model.linear_model(90.0).K - no_creep.K
    assert np.linalg.norm(K_creep - K_creep.T) / np.linalg.norm(K_creep) > 0.5


@pytest.mark.slow
@pytest.mark.parametrize("speed_kmh, kind, band_hz, grows", [(90.0, "lateral", (1.0, 1.5), False),
                                                             (200.0, "lateral", (1.0, 1.5), False)])
def test_the_nonlinear_engine_started_on_an_eigenvector_follows_its_eigenvalue(full_model, speed_kmh, kind, band_hz,
                                                                               grows):
    """Second method: the non-linear engine (FASTSIM, full contact) started at the running equilibrium plus the real
    part of a carbody eigenvector (0.5 mm of sway, or 0.5 mrad of yaw), oscillates at the eigenvalue's frequency and
    decays or grows at its real part. Tolerance on the rate: the creep law (FASTSIM's spin moment and discretisation
    against Kalker's linear theory) moves Re lambda by up to 0.006 1/s (measured with ``creep_law="fastsim"``).
    engine-2.2.0: the carbody sway (1.32 Hz at 90 km/h, 1.26 Hz at 200 km/h, zeta 0.095 and 0.04) is stable at both
    speeds. Above the linear critical speed (315 km/h) the unstable mode is the carbody yaw (body hunting, 1.69 Hz at
    340 km/h), but the non-linear engine started on its eigenvector oscillates at 0.98 Hz instead: not explained yet,
    so no growing case is asserted. (engine-2.1.0, softer lateral track and dampers: the sway itself went unstable;
    90 km/h -0.303 against -0.309 1/s linear, 200 km/h +0.026 against +0.030 1/s.)"""
    from scipy.signal import find_peaks

    from trackdamage.solver import integrate

    lin = full_model.linear_model(speed_kmh)
    A, pos = lin.state_matrix()
    lam, vec = scipy.linalg.eig(A)
    branch = [m for m in eigenmodes(lin, 30.0).modes
              if m.body == "carbody" and m.kind == kind and band_hz[0] < m.frequency_hz < band_hz[1]]
    mode = min(branch, key=lambda m: abs(m.damping_ratio))
    u = vec[:, int(np.argmin(abs(lam - mode.eigenvalue)))]
    icb = lin.labels.index("carbody.y" if kind == "lateral" else "carbody.yaw")
    u = u / u[list(pos).index(icb)] * 5e-4
    q0, v0 = lin.q0.copy(), lin.v0.copy()
    q0[pos] += u[:len(pos)].real
    v0 += u[len(pos):].real
    model = full_model.model
    model.set(V=speed_kmh / 3.6)
    dt = full_model.simulation.dt
    h = integrate(model, q0, v0, int(8.0 / dt), dt, out_every=20)
    y = h.q[:, icb] - lin.q0[icb]
    peaks, _ = find_peaks(np.abs(y), distance=int(0.3 / (h.t[1] - h.t[0])))
    peaks = peaks[h.t[peaks] > 1.0]
    rate = np.polyfit(h.t[peaks], np.log(np.abs(y[peaks])), 1)[0]
    freq = 1.0 / (2.0 * np.mean(np.diff(h.t[peaks])))
    assert freq == pytest.approx(mode.frequency_hz, rel=5e-3)
    assert rate == pytest.approx(mode.eigenvalue.real, abs=0.01)
    assert (rate > 0.0) == grows and (mode.damping_ratio < 0.0) == grows
