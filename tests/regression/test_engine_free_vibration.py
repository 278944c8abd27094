"""Free vibration of the engine vs analytic linear sub-models built here, independently of the engine's assembly.

References: the eigenvalues of small hand-written mass/stiffness(/damping) matrices of the classical sub-models
(Wickens, *Fundamentals of Rail Vehicle Dynamics*, ch. 2 two-mass bounce/pitch models; Jenkins et al. 1974 /
Knothe & Grassie 1993 for the unsprung mass on the track), with Table A1 masses and stiffnesses and the Hertz
constant linearised at the static wheel load, k_H = 1.5 C_H^(2/3) P0^(1/3).
"""

from __future__ import annotations

import functools

import math
import shutil

import numpy as np
import pytest
import scipy.linalg as sl
from scipy.optimize import curve_fit

from trackdamage.config import RunConfig
from trackdamage.params import __file__ as params_init
from trackdamage.simulation import Simulation as _Simulation, hertz_tangent_stiffness
from trackdamage.solver import integrate

# These tests validate engine I, the vertical-longitudinal model (model="vertical"); engine II (the default
# full model) has its own tests in tests/regression/test_engine2_*.py and tests/unit/test_lateral_*.py.
Simulation = functools.partial(_Simulation, model="vertical")


PARAMS = __import__("pathlib").Path(params_init).parent


def _fit_frequency(t, y):
    """Frequency (Hz) of a single damped cosine fitted to y(t)."""
    yc = y - y[-1]
    zc = np.where(np.diff(np.sign(yc - yc.mean())) != 0)[0]
    w0 = math.pi / np.mean(np.diff(t[zc]))

    def f(t, A, s, w, ph, c):
        return A * np.exp(-s * t) * np.cos(w * t + ph) + c

    p, _ = curve_fit(f, t, y, p0=[y[0] - y[-1], 1.0, w0, 0.0, y[-1]], maxfev=20000)
    return p[2] / (2 * math.pi)


def _free_response(sim, dof, amp, duration, out_every=10):
    m = sim.model
    q0 = sim.static_equilibrium()
    i = m.dofmap.labels().index(dof)
    q = q0.copy()
    q[i] += amp
    dt = sim.dt
    h = integrate(m, q, np.zeros_like(q), int(duration / dt), dt, out_every=out_every)
    return h.t, h.q[:, i]


def _damped_frequencies(M, K, C):
    n = len(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    ev = np.linalg.eigvals(A)
    ev = ev[ev.imag > 0]
    return np.sort(ev.imag) / (2 * math.pi)


@pytest.fixture(scope="module")
def sim():
    return Simulation(RunConfig(speed_kmh=30, flat_length_mm=0, irregularity="none"))


def _wheel_track_stiffness(sim):
    kH = hertz_tangent_stiffness(sim.contact.C_H, sim.static_wheel_load)
    kt = 1 / (1 / 280e6 + 1 / 75e6)
    return kH, 1 / (1 / kt + 1 / kH)


def test_carbody_bounce_frequency(sim):
    """2-DOF: carbody on 12 secondary springs on the bogie frames (+ sprung motor halves) on 8 primary springs in
    series with the 8 wheel-track stiffnesses."""
    kH, kw = _wheel_track_stiffness(sim)
    m1 = 61882.0
    m2 = 2 * 4698.5 + 4 * 0.5 * 3068.0
    k1 = 12 * 5570e3
    k2 = 1 / (1 / (8 * 2910e3) + 1 / (8 * kw))
    f_ref = np.sqrt(sl.eigh(np.array([[k1, -k1], [-k1, k1 + k2]]), np.diag([m1, m2]), eigvals_only=True))[0] / (2 * math.pi)
    t, z = _free_response(sim, "carbody.z", 0.01, 2.0)
    f = _fit_frequency(t, z)
    assert 1.5 < f_ref < 3.5
    assert f == pytest.approx(f_ref, rel=0.02)


def test_carbody_pitch_frequency(sim):
    """2-DOF: carbody pitch with the two bogies bouncing in antiphase (bogie centres at +-4.45 m)."""
    kH, kw = _wheel_track_stiffness(sim)
    J = 1539990.0
    mb = 4698.5 + 2 * 0.5 * 3068.0
    ksb = 6 * 5570e3
    kpb = 1 / (1 / (4 * 2910e3) + 1 / (4 * kw))
    L = 4.45
    K = np.array([[2 * ksb * L * L + 2 * 2 * 5570e3 * 0.35**2, 2 * ksb * L], [2 * ksb * L, 2 * ksb + 2 * kpb]])
    f_ref = np.sqrt(sl.eigh(K, np.diag([J, 2 * mb]), eigvals_only=True))[0] / (2 * math.pi)
    t, th = _free_response(sim, "carbody.pitch", 0.002, 2.0)
    assert _fit_frequency(t, th) == pytest.approx(f_ref, rel=0.02)


def test_p2_resonance_frame_mounted_motor(tmp_path):
    """Unsprung mass on the track (P2 mode): 3-DOF wheelset - Hertz - rails - fasteners - sleeper - ballast, primary
    springs to the (much heavier) bogie as ground; frame-mounted motors so the unsprung mass is the wheelset."""
    p = tmp_path / "frame.toml"
    shutil.copy(PARAMS / "ye2021_bobo_locomotive.toml", p)
    p.write_text(p.read_text().replace('\nsuspension = "axle_hung"', '\nsuspension = "frame_mounted"'))
    sim = Simulation(RunConfig(speed_kmh=30, flat_length_mm=0, irregularity="none", vehicle=str(p)))
    kH, _ = _wheel_track_stiffness(sim)
    kH2 = 2 * kH
    M = np.diag([3562.0, 2 * 165.0, 330.0])
    K = np.array([[kH2 + 2 * 2910e3, -kH2, 0], [-kH2, kH2 + 2 * 280e6, -2 * 280e6], [0, -2 * 280e6, 2 * 280e6 + 2 * 75e6]])
    C = np.array([[2 * 10e3 + 2 * 30e3, -2 * 10e3, 0], [-2 * 10e3, 2 * 10e3 + 2 * 63e3, -2 * 63e3],
                  [0, -2 * 63e3, 2 * 63e3 + 2 * 94e3]])
    f_ref = _damped_frequencies(M, K, C)[0]
    t, z = _free_response(sim, "wheelset1.z", 2e-4, 0.1, out_every=4)
    assert 15 < f_ref < 60
    assert _fit_frequency(t, z) == pytest.approx(f_ref, rel=0.02)


def test_p2_resonance_axle_hung_motor(sim):
    """Axle-hung motor: the wheelset carries the motor as a lever pivoting on the axle with its nose on a spring
    (rigid-body kinematics: motor CoG z = z_w + e beta, nose z = z_w + l beta), 4-DOF with rails and sleeper."""
    kH, _ = _wheel_track_stiffness(sim)
    mw, m, J, e, l, kn, cn = 3562.0, 3068.0, 350.0, 0.45, 0.9, 10e6, 3e4
    M = np.array([[mw + m, m * e, 0, 0], [m * e, m * e * e + J, 0, 0], [0, 0, 330.0, 0], [0, 0, 0, 330.0]])

    def mat(kn, kp, kc, kf, kb):
        out = np.zeros((4, 4))
        for k, g in ((kn, [1, l, 0, 0]), (kp, [1, 0, 0, 0]), (kc, [1, 0, -1, 0]), (kf, [0, 0, 1, -1]), (kb, [0, 0, 0, 1])):
            g = np.array(g, dtype=float)
            out += k * np.outer(g, g)
        return out

    K = mat(kn, 2 * 2910e3, 2 * kH, 2 * 280e6, 2 * 75e6)
    C = mat(cn, 2 * 30e3, 2 * 10e3, 2 * 63e3, 2 * 94e3)
    f = _damped_frequencies(M, K, C)
    f_p2 = f[1]  # f[0] is the motor's own pitch-on-nose mode (~14 Hz)
    t, z = _free_response(sim, "wheelset1.z", 2e-4, 0.1, out_every=4)
    assert _fit_frequency(t, z) == pytest.approx(f_p2, rel=0.03)
