"""Engine II model assembly, static equilibrium, compiled-vs-interpreted kernel, determinism and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from trackdamage.config import RunConfig
from trackdamage.contact.tables import CH, GAMMA
from trackdamage.errors import InputError
from trackdamage.simulation import Simulation
from trackdamage.solver import integrate
from trackdamage.solver.equilibrium import static_residual
from trackdamage.solver.variants import full as KL
from trackdamage.vehicle import vehicle_mass

SHORT = 5.0 + 2 * math.pi * 0.625 + 0.2


@pytest.fixture(scope="module")
def sim():
    return Simulation(RunConfig(speed_kmh=60, flat_length_mm=0, irregularity="none", distance_m=SHORT))


def test_dofs_of_the_full_model(sim):
    labels = sim.model.dofmap.labels()
    for b in ("carbody", "bogie1", "bogie2", "wheelset1", "wheelset4"):
        assert f"{b}.y" in labels and f"{b}.yaw" in labels
    for b in ("motor1", "rail1L", "rail4R", "sleeper2"):
        assert f"{b}.y" in labels
    assert "rail1L.roll" in labels and "sleeper2.roll" in labels  # rail and sleeper roll (SIMPACK moving track)


def test_static_equilibrium_carries_the_weight_and_balances_the_rails_laterally(sim):
    m = sim.model
    q0 = sim.static_equilibrium()
    m.set(CREEP_ON=0)  # at rest (the static state has no rolling)
    assert np.max(np.abs(static_residual(m, q0))) < 1e-6 * vehicle_mass(sim.vehicle) * 9.81
    # vertical wheel forces carry the vehicle weight (masses, Table A1)
    wout = np.zeros((len(m.wheel_names), KL.NOUT))
    acc = np.empty(m.ndof)
    KL.rhs(q0, np.zeros(m.ndof), 0.0, *m.kernel_args(), acc, wout, m.new_hold(), False)
    m.set(CREEP_ON=1)
    assert wout[:, KL.O_Q].sum() == pytest.approx(vehicle_mass(sim.vehicle) * 9.81, rel=1e-6)
    # each rail is pushed outward by the lateral component of its normal force; the two rails' loads are equal and
    # opposite on the shared sleeper, which stays put, so only the lateral fastener deflects: k_fy e = Y with e the
    # outward displacement of the rail foot, y_rail + (foot below CoG) roll_rail (the lumped lateral fastener of the
    # continuous rail)
    from trackdamage.track.continuous_rail import lumped_track_support

    ks = lumped_track_support(sim.track)["fastener_y"]
    foot_below_cg = 0.172 * math.cos(math.atan(1 / 40)) - sim.track["rail"]["cg_depth"] * math.cos(math.atan(1 / 40))
    labels = m.dofmap.labels()
    for w, name in enumerate(m.wheel_names):
        side = name[-1]
        rail = f"rail{name[0]}{side}"
        y_foot = q0[labels.index(f"{rail}.y")] + foot_below_cg * q0[labels.index(f"{rail}.roll")]
        outward = y_foot if side == "L" else -y_foot
        assert ks * outward == pytest.approx(wout[w, KL.O_Y], rel=1e-3)
        # and that force is N sin(gamma) at the static shift and relative roll (tread contact), gamma turned from the
        # rail's frame to the ground's by the rail's roll
        s = wout[w, KL.O_S]
        sig = 1.0 if side == "L" else -1.0
        roll_rail = q0[labels.index(f"{rail}.roll")]
        psi = sig * (q0[labels.index(f"wheelset{name[0]}.roll")] - roll_rail)
        g = sim.contact_table.at(0, GAMMA, s, psi) + sig * roll_rail
        # plus the Hertz potential's gradient through C_H(s): 2/5 dn^(5/2) dC_H/ds (trackdamage.solver.variants.full docstring)
        t = sim.contact_table
        N = wout[w, KL.O_N]
        C = t.at(0, CH, s, psi)
        i = int((s - t.s0) // t.ds)
        s_a, s_b = t.s0 + i * t.ds, t.s0 + (i + 1) * t.ds
        dC_ds = (t.at(0, CH, s_b, psi) - t.at(0, CH, s_a, psi)) / t.ds
        extra = 0.4 * (N / C) ** (5 / 3) * dC_ds
        assert wout[w, KL.O_Y] == pytest.approx(N * math.sin(g) + extra, rel=1e-3)
    # symmetric vehicle on a perfect track: no lateral offset of the bodies
    for b in ("carbody", "bogie1", "wheelset1"):
        assert abs(q0[labels.index(f"{b}.y")]) < 1e-9


def test_elastic_contact_is_conservative_its_stiffness_matrix_is_symmetric():
    """Without creep and damping the wheel-rail contact is a Hertz spring, whose forces derive from a potential
    (V = 2/5 C_H dn^(5/2)): the Jacobian of the contact forces at the static equilibrium must be symmetric. An
    antisymmetric part is a spurious circulatory stiffness that can pump energy into the motion (flutter); measured
    against the stiffness each pair of DOFs has in the model, sqrt(K_aa K_bb) (contact and suspension/track), it
    must be small. Checked for the lateral, vertical and roll DOFs of a wheelset and its two rails."""
    sim = Simulation(RunConfig(speed_kmh=30, flat_length_mm=0, irregularity="none", distance_m=SHORT))
    m = sim.model
    q0 = sim.static_equilibrium()
    m.set(CREEP_ON=0)
    labels = m.dofmap.labels()
    names = ["wheelset1.y", "wheelset1.z", "wheelset1.roll", "rail1L.y", "rail1L.z", "rail1L.roll", "rail1R.y",
             "rail1R.z", "rail1R.roll"]
    idx = [labels.index(n) for n in names]

    def jacobian():
        h = 1e-7
        J = np.empty((len(idx), len(idx)))
        for b, j in enumerate(idx):
            dq = np.zeros_like(q0)
            dq[j] = h
            J[:, b] = -(static_residual(m, q0 + dq) - static_residual(m, q0 - dq))[idx] / (2 * h)
        return J

    scale = np.sqrt(np.abs(np.diag(jacobian())))
    m.elements.stiffness[:] = 0.0  # the elements are symmetric by construction (k g g^T): measure the contact
    J = jacobian()
    asym = np.abs(J - J.T) / np.outer(scale, scale)
    worst = np.unravel_index(np.argmax(asym), asym.shape)
    # 0.9 % measured; without the Hertz potential's C_H-gradient term (trackdamage.solver.variants.full docstring) it is 4.7 %
    assert asym.max() < 0.02, (names[worst[0]], names[worst[1]], asym.max())
    # and the contact does couple these DOFs (the check is not vacuous): rail roll with the rail's lateral motion
    i, j = names.index("rail1L.y"), names.index("rail1L.roll")
    assert abs(J[i, j]) > 0.01 * scale[i] * scale[j]


def test_compiled_kernel_matches_pure_python_twin():
    """Same source compiled and interpreted (fastsim vs fastsim_py) through a flat impact with a lateral perturbation
    and the irregularity fade-in: agreement to round-off."""
    sim = Simulation(RunConfig(speed_kmh=90, flat_length_mm=40, distance_m=SHORT, seed=3, irregularity="erri-high"))
    m = sim.model
    m.set(NX=6, NY=6, DEF_ON=0.0, DEF_PHASE=-0.03)  # impact within the first steps
    q0 = sim.static_equilibrium()
    labels = m.dofmap.labels()
    q0[labels.index("wheelset1.y")] += 0.002
    q0[labels.index("wheelset1.yaw")] += 0.001
    v0 = sim.initial_velocity(q0)
    n = 120
    a = integrate(m, q0, v0, n, sim.dt)
    b = integrate(m, q0, v0, n, sim.dt, pure_python=True)
    assert np.max(a.full[:, :, 0]) > 1.3 * sim.static_wheel_load  # the impact is inside the span
    assert np.allclose(a.full, b.full, rtol=1e-9, atol=1e-6)
    assert np.allclose(a.q, b.q, rtol=1e-9, atol=1e-12)


def test_same_seed_same_numbers():
    cfg = RunConfig(speed_kmh=60, flat_length_mm=10, distance_m=SHORT, seed=4)
    a, b = Simulation(cfg).run().summary, Simulation(cfg).run().summary
    for k in ("Q_kN", "Y_kN", "Y_qst_kN", "Tgamma_J_per_m", "R_cf", "T_cf"):
        assert a[k] == b[k]


def test_dataset_has_the_engine2_variables_with_units():
    r = Simulation(RunConfig(speed_kmh=90, flat_length_mm=20, distance_m=SHORT, output_every=20)).run()
    ds = r.dataset
    for v, u in (("vertical_force", "N"), ("lateral_force", "N"), ("creepage_y", "1"), ("spin", "1/m"),
                 ("tgamma", "J/m"), ("tgamma_without_spin", "J/m"), ("lateral_shift", "m"),
                 ("flange_normal_force", "N")):
        assert ds[v].attrs["units"] == u
    s = r.summary
    for k in ("Q_kN", "Q_static_kN", "T_s", "T_cf", "Tgamma_J_per_m", "R_cf", "wheel", "sim_s", "wall_s", "Y_kN",
              "Y_qst_kN", "Y_over_Q"):
        assert k in s
    assert np.all(ds.tgamma.values >= 0.0) and np.all(np.isfinite(ds.lateral_force.values))


def test_bad_input():
    with pytest.raises(InputError, match="model"):
        Simulation(RunConfig(), model="lateral-only")
    sim = Simulation(RunConfig(speed_kmh=60, distance_m=SHORT, irregularity="none"))
    with pytest.raises(InputError, match="wheelset9"):
        sim.run(perturbation={"wheelset9.y": 0.001})
