"""Linear modal analysis of the full model (engine II) on straight, perfect track: modes, damping, linear stability.

Method
------
The model is linearised about its **running equilibrium** at speed V on straight perfect track: the steady state of
the equations of motion with creep, rolling at constant speed (wheelset spin rates unknowns, spin angles and the
vehicle's longitudinal position force-free), found by Newton's method from the static equilibrium
(:func:`trackdamage.solver.equilibrium.static_equilibrium`). It differs from the static one: the spin creepage of the
coned treads (phi ~ -sigma sin(gamma)/r0) gives every wheel a steady lateral creep force f23 phi (about 2 kN with
Table A1), which on the soft lateral track support of Table A1 moves the rails by about 1 mm and the contact points
by a quarter of a millimetre, enough to change the small-amplitude contact geometry and the linear stability
(measured: the carbody's 1.1 Hz lateral mode at 250 km/h grows at 0.11 1/s about the static point, is nearly neutral
about the running one, as the non-linear simulation).

About that state the compiled right-hand side (:mod:`trackdamage.solver.variants.full`) is differentiated by
central differences with respect to the positions and the velocities, ``M q'' + C q' + K q = 0`` with K = -dF/dq,
C = -dF/dq', the creep switched to **Kalker's linear theory** (kernel switch ``CREEP_ON = 2``; J.J. Kalker, *On
the rolling contact of two elastic bodies in the presence of dry friction*, thesis, Delft 1967; *Three-dimensional
elastic bodies in rolling contact*, Kluwer 1990)::

    Fx = -f11 xi,  Fy = -f22 eta - f23 phi,  Mz = f23 eta - f33 phi,
    f11 = G ab C11,  f22 = G ab C22,  f23 = G (ab)^1.5 C23,  f33 = G (ab)^2 C33

with a = A1 N^(1/3), b = B1 N^(1/3), C11, C22, C23 from the contact table at each wheel's (s, psi) and C33 from
:func:`trackdamage.contact.kalker.kalker_c33` at the equilibrium ellipse (one value; its variation with a/b is
neglected). So the linear model has exactly the non-linear model's contact geometry, table interpolation, force
directions and creepage definitions: the Hertz tangent stiffness 3/2 C_H delta^(1/2) and contact damping, the
gravitational and geometric stiffness (lift, contact angle, levers and C_H as functions of s and psi), the creepages
from the velocities, and the variation of the creep coefficients and force directions with the state about the
steady creep forces. Kalker's linear theory rather than FASTSIM: FASTSIM's small-creep limit equals it for Fx and Fy
(by construction of its flexibilities) but not for the spin moment, and FASTSIM's cell discretisation is not smooth
enough to differentiate. (Measured: a central difference of the FASTSIM kernel about its own running equilibrium
gives damping ratios within 0.005 and frequencies within 0.4 % of these at 90 and 250 km/h; that equilibrium,
s = -0.271 mm, is the steady state the non-linear simulation settles to, against s = -0.286 mm with Kalker's law.)

Eigen-solution: the first-order form x = (q without the wheelset spin angles, q'), x' = A x (spin angles carry no
force without a flat and are dropped; their rates stay), ``scipy.linalg.eig``; eigenvalue lambda gives frequency
f = |Im lambda| / 2 pi and damping ratio zeta = -Re lambda / |lambda|. Each complex pair is one mode (the root with
Im > 0); an overdamped (real) root is kept only if it grows (a divergence, zeta = -1); the rigid-body roots of the
force-free whole-vehicle longitudinal motion and speed (|lambda| below ``RIGID_TOL``) are dropped. A mode's
``body`` is the body with the largest share of its kinetic energy sum m_i |lambda u_i|^2 (diagonal mass matrix),
its ``kind`` the DOF of that body with the largest share (``KIND`` maps DOF names to mode kinds).

Linear critical speed: the lowest speed at which some mode has Re lambda > 0 (scan, then bisection,
:func:`linear_critical_speed`). It is the onset of instability for infinitesimal amplitudes; the non-linear
:func:`trackdamage.analysis.stability.critical_speed` perturbs by 4 mm and sees the finite-amplitude contact geometry
(contact jumps of the profiles, docs/engine.md), so the two need not agree.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, SimulationError
from ..validation import positive

__all__ = ["LinearModel", "Mode", "ModalResult", "linearise", "running_equilibrium", "spin_coefficient",
           "eigenmodes", "modal_analysis", "ModalModel", "linear_critical_speed", "body_kind", "KIND"]

#: DOF kind -> mode kind
KIND = {"x": "longitudinal", "y": "lateral", "z": "bounce", "roll": "roll", "pitch": "pitch", "yaw": "yaw",
        "spin": "spin"}
#: |lambda| (rad/s) below which a root is a rigid-body mode (the force-free whole-vehicle longitudinal position and
#: speed, a double root split by the Jacobian's rounding to a few 1e-6), not a vibration
RIGID_TOL = 1e-4
#: bodies of the vehicle whose modes the root locus shows
VEHICLE_KINDS = ("carbody", "bogie", "wheelset")
#: creep laws of the linearisation: the kernel's I_CREEP_ON switch
CREEP_LAWS = {"kalker": 2, "fastsim": 1, "none": 0}


def body_kind(body: str) -> str:
    """'bogie2' -> 'bogie', 'rail3L' -> 'rail': the kind of a body from its name.

    Parameters
    ----------
    body : str
        Body name.

    Returns
    -------
    str
    """
    return re.sub(r"\d+[LR]?$", "", body)


#: central-difference steps: positions (m, rad) and velocities (m/s, rad/s)
H_Q = 1e-8
H_V = 1e-6


@dataclass
class LinearModel:
    """``M q'' + C q' + K q = 0`` about the equilibrium (``q0``, ``v0``) at ``speed`` (m/s); per-DOF ``bodies``,
    ``dofs``."""

    mass: np.ndarray
    K: np.ndarray
    C: np.ndarray
    labels: list[str]
    bodies: list[str]
    dofs: list[str]
    speed: float
    q0: np.ndarray
    v0: np.ndarray
    shift: np.ndarray  # per wheel: lateral shift s of the contact table at the equilibrium (m)

    def clamped(self, held) -> "LinearModel":
        """The sub-model with ``held`` fixed at the equilibrium (their rows and columns removed): body names (all
        their DOFs) or DOF labels such as ``"wheelset1.roll"``.

        Parameters
        ----------
        held : iterable of str
            Body names or DOF labels (e.g. ``"wheelset1.roll"``) to hold fixed.

        Returns
        -------
        LinearModel
        """
        held = set(held)
        unknown = held - set(self.bodies) - set(self.labels)
        if unknown:
            raise InputError(f"unknown bodies or DOFs {sorted(unknown)} (bodies: {sorted(set(self.bodies))})")
        keep = np.array([i for i, (b, lab) in enumerate(zip(self.bodies, self.labels))
                         if b not in held and lab not in held], dtype=int)
        if keep.size == 0:
            raise InputError("holding every DOF leaves no model")
        sub = np.ix_(keep, keep)
        return LinearModel(self.mass[keep], self.K[sub], self.C[sub], [self.labels[i] for i in keep],
                           [self.bodies[i] for i in keep], [self.dofs[i] for i in keep], self.speed, self.q0[keep],
                           self.v0[keep], self.shift)

    def state_matrix(self) -> tuple[np.ndarray, np.ndarray]:
        """(A, pos): first-order matrix for x = (q[pos], q'), pos = the DOFs other than spin angles."""
        n = len(self.mass)
        pos = np.array([i for i, d in enumerate(self.dofs) if d != "spin"], dtype=int)
        spin = [i for i, d in enumerate(self.dofs) if d == "spin"]
        if spin and np.any(self.K[:, spin] != 0.0):
            raise SimulationError("the wheelset spin angles carry forces (a wheel flat?): not a straight-track model")
        m = len(pos)
        A = np.zeros((m + n, m + n))
        A[np.arange(m), m + pos] = 1.0
        A[m:, :m] = -self.K[:, pos] / self.mass[:, None]
        A[m:, m:] = -self.C / self.mass[:, None]
        return A, pos


@dataclass(frozen=True)
class Mode:
    """One mode: frequency (Hz), damping ratio, dominant body and kind; ``eigenvalue`` lambda (1/s)."""

    frequency_hz: float
    damping_ratio: float
    body: str
    kind: str
    eigenvalue: complex
    energy_share: float

    def as_dict(self) -> dict:
        return {"frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio, "body": self.body,
                "kind": self.kind}


@dataclass
class ModalResult:
    """Modes of the linear model at ``speed_kmh``, sorted by frequency; ``max_real`` the largest Re lambda (1/s) of
    all non-rigid roots (> 0: unstable)."""

    speed_kmh: float
    modes: list[Mode]
    max_real: float

    def as_dict(self) -> dict:
        return {"speed_kmh": self.speed_kmh, "modes": [m.as_dict() for m in self.modes]}


# --------------------------------------------------------------------------------------------------------------------
def _forces(model, q, v, creep: int):
    """Generalised forces (N, N m) of the kernel at (q, v), t = 0, with creep law ``creep`` (``I_CREEP_ON``: 0 none,
    1 FASTSIM, 2 Kalker linear), and its per-wheel outputs."""
    saved = model.get("CREEP_ON")
    model.set(CREEP_ON=creep)
    try:
        acc = np.empty(model.ndof)
        wout = np.zeros((len(model.wheels), len(model.variant.outputs)))
        st = model.variant.kernel().rhs(np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(v, dtype=float),
                                        0.0, *model.kernel_args(), acc, wout, model.new_hold(), False)
    finally:
        model.set(CREEP_ON=saved)
    if st != 0:
        raise SimulationError("the linearisation point lies outside the contact table")
    return acc / model.minv, wout


def _jacobian(fun, x0: np.ndarray, h: float) -> np.ndarray:
    """Central-difference Jacobian of ``fun`` (returning a flat array) at x0, step h."""
    cols = []
    for j in range(x0.size):
        d = np.zeros_like(x0)
        d[j] = h
        cols.append((fun(x0 + d) - fun(x0 - d)) / (2.0 * h))
    return np.stack(cols, axis=1)


def spin_coefficient(model, q0: np.ndarray, table, nu: float) -> float:
    """Kalker's C33 of the first wheel's tread contact at ``q0`` (its ellipse a/b from the table).

    Parameters
    ----------
    model, q0 : Model, numpy.ndarray
        As in :func:`linearise` (units there).
    table : ContactTable
        The contact table (ellipse semi-axes per unit load, m/N^(1/3)).
    nu : float
        Poisson's ratio [1].

    Returns
    -------
    float
        C33 [1].
    """
    from ..contact import tables as T
    from ..contact.kalker import kalker_c33

    _, w0 = _forces(model, q0, np.zeros(model.ndof), 0)
    irr_roll = model.wheel_int(0, "RAILROLL")
    sig = model.wheel_float(0, "SIGMA")
    psi = sig * (q0[model.wheel_int(0, "ROLL")] - (q0[irr_roll] if irr_roll >= 0 else 0.0))
    s = w0[0, model.variant.outputs.index("S")]
    ratio = table.at(0, T.A1, s, psi) / table.at(0, T.B1, s, psi)
    c33 = kalker_c33(ratio, nu)
    if not math.isfinite(c33):
        raise InputError(f"no Kalker C33 for the contact ellipse a/b = {ratio:.3g} (outside 0.1 ... 10)")
    return c33


def running_equilibrium(model, q0: np.ndarray, v0: np.ndarray, creep: int = 2, tol: float = 1e-12,
                        max_iter: int = 30) -> tuple[np.ndarray, np.ndarray]:
    """Steady state (q, q') at the model's speed with creep law ``creep``: all accelerations zero, velocities zero
    but the wheelset spin rates (unknowns in place of the force-free spin angles). Damped Newton from (q0, v0) with
    a central-difference Jacobian, least squares for the force-free whole-vehicle longitudinal position.

    Parameters
    ----------
    model : Model
        An engine II model (speed in its slots, m/s).
    q0 : numpy.ndarray
        Static equilibrium coordinates [m or rad].
    v0 : numpy.ndarray
        Initial velocities [m/s or rad/s].
    creep : int, optional
        Creep law of the kernel (its ``CREEP_ON`` slot: 0 none, 1 FASTSIM, 2 Kalker linear).
    tol : float, optional
        Convergence tolerance on the Newton step [m or rad, m/s or rad/s].
    max_iter : int, optional
        Newton iterations at most.

    Returns
    -------
    tuple of numpy.ndarray
        q [m or rad] and q' [m/s or rad/s].
    """
    spin = np.array(sorted({model.wheel_int(w, "SPIN") for w in range(len(model.wheels))}), dtype=int)

    def split(z):
        q = z.copy()
        q[spin] = q0[spin]
        v = np.zeros_like(z)
        v[spin] = z[spin]
        return q, v

    def residual(z):
        return _forces(model, *split(z), creep)[0]

    z = q0.copy()
    z[spin] = v0[spin]
    scale = np.max(np.abs(model.fgravity / model.minv))
    r = residual(z)
    for _ in range(max_iter):
        J = _jacobian(residual, z, H_Q)
        step = np.linalg.lstsq(J, -r, rcond=1e-12)[0]
        lam = 1.0
        rn0 = np.linalg.norm(r)
        while True:
            zn = z + lam * step
            rn = residual(zn)
            if np.linalg.norm(rn) < rn0 or lam < 1e-3:
                break
            lam *= 0.5
        z, r = zn, rn
        if np.max(np.abs(lam * step)) < tol or np.max(np.abs(r)) < 1e-10 * scale:
            break
    if np.max(np.abs(r)) > 1e-6 * scale:
        raise SimulationError(f"running equilibrium did not converge (residual {np.max(np.abs(r)):.3g} N)")
    return split(z)


def linearise(model, q0: np.ndarray, speed: float, spin_rate: float = 0.0, c33: float = 0.0,
              creep: bool = True, creep_law: str = "kalker") -> LinearModel:
    """The linear model (module docstring) of the engine II :class:`~trackdamage.solver.model.Model`
    ``model`` at ``speed`` (m/s), about its running equilibrium found from the static one ``q0`` with wheelset spin
    rates ``spin_rate`` (rad/s beyond V/R0); ``c33`` Kalker's spin coefficient (:func:`spin_coefficient`).
    ``creep=False``: without creep forces, about ``q0`` (the contact's normal part and the suspension only);
    ``creep_law="fastsim"`` differentiates the kernel's FASTSIM instead (a cross-check, module docstring).

    Parameters
    ----------
    model : Model
        An engine II model.
    q0 : numpy.ndarray
        Static equilibrium coordinates [m or rad].
    speed : float
        Vehicle speed [m/s].
    spin_rate : float, optional
        Wheelset spin rate beyond V/R0 [rad/s].
    c33 : float, optional
        Kalker's spin coefficient C33 [1].
    creep : bool, optional
        Include the linearised creep forces.
    creep_law : str, optional
        ``"kalker"`` or ``"fastsim"``.

    Returns
    -------
    LinearModel
    """
    if creep_law not in ("kalker", "fastsim"):
        raise InputError(f"creep_law must be 'kalker' or 'fastsim', got {creep_law!r}")
    if not (math.isfinite(speed) and speed > 0.0):
        raise InputError(f"speed must be > 0 m/s, got {speed!r}")
    saved = (model.get("V"), model.get("C33"), model.layout, model.get("DEFECTS_ON"), model.fext)
    model.set(V=speed, C33=c33, DEFECTS_ON=0)
    model.layout = np.zeros_like(model.layout)
    model.fext = model.fgravity
    law = CREEP_LAWS[creep_law] if creep else 0
    try:
        q = np.asarray(q0, dtype=float).copy()
        v = np.zeros(model.ndof)
        v[[model.wheel_int(i, "SPIN") for i in range(len(model.wheels))]] = spin_rate
        if creep:
            q, v = running_equilibrium(model, q, v, law)
        _, w = _forces(model, q, v, law)
        if np.any(w[:, model.variant.outputs.index("NFL")] > 0.0):
            raise InputError("a wheel is in flange contact at the equilibrium: the linear model does not apply")
        K = -_jacobian(lambda x: _forces(model, x, v, law)[0], q, H_Q)
        C = -_jacobian(lambda x: _forces(model, q, x, law)[0], v, H_V)
    finally:
        model.set(V=saved[0], C33=saved[1], DEFECTS_ON=saved[3])
        model.layout, model.fext = saved[2], saved[4]
    entries = model.dofmap.entries
    return LinearModel(1.0 / model.minv, K, C, model.dofmap.labels(), [b for b, _ in entries],
                       [d for _, d in entries], speed, q, v, w[:, model.variant.outputs.index("S")].copy())


def eigenmodes(lin: LinearModel, max_hz: float = math.inf) -> ModalResult:
    """Modes of ``lin`` below ``max_hz`` (module docstring), sorted by frequency.

    Parameters
    ----------
    lin : LinearModel
        The linear model.
    max_hz : float, optional
        Upper frequency limit [Hz].

    Returns
    -------
    ModalResult
    """
    import scipy.linalg

    A, pos = lin.state_matrix()
    lam, vec = scipy.linalg.eig(A)
    m = len(pos)
    bodies = lin.bodies
    names = list(dict.fromkeys(bodies))
    body_idx = np.array([names.index(b) for b in bodies])
    modes = []
    max_real = -math.inf
    for k, lk in enumerate(lam):
        mag = abs(lk)
        if mag < RIGID_TOL:
            continue
        max_real = max(max_real, lk.real)
        if lk.imag < 0.0 or (lk.imag == 0.0 and lk.real <= 0.0):
            continue  # the conjugate root carries the same mode; stable real roots are not vibrations
        f = abs(lk.imag) / (2.0 * math.pi)
        if f >= max_hz:
            continue
        vel = vec[m:, k]
        energy = lin.mass * np.abs(vel) ** 2
        per_body = np.bincount(body_idx, weights=energy, minlength=len(names))
        jb = int(np.argmax(per_body))
        in_body = np.where(body_idx == jb, energy, -1.0)
        jd = int(np.argmax(in_body))
        share = float(per_body[jb] / per_body.sum())
        modes.append(Mode(float(f), float(-lk.real / mag), names[jb], KIND[lin.dofs[jd]], complex(lk), share))
    modes.sort(key=lambda md: (md.frequency_hz, md.damping_ratio))
    return ModalResult(float("nan"), modes, float(max_real))


class ModalModel:
    """The full model of a run configuration on straight perfect track, built once, linearised at any speed.

    ``config``: a :class:`~trackdamage.config.RunConfig` (its vehicle and track parameter sets are used; irregularity,
    flat and speed are ignored: perfect track, no flat).

    Parameters
    ----------
    config : RunConfig, optional
        Chooses the vehicle and track parameter sets (default: the paper's).
    """

    def __init__(self, config=None):
        from ..config import RunConfig
        from ..contact.tables import RADIUS
        from ..simulation import Simulation

        if config is None:
            config = RunConfig()
        if not isinstance(config, RunConfig):
            raise InputError(f"config must be a RunConfig, got {type(config).__name__}")
        cfg = config.updated(irregularity="none", flat_length_mm=0.0, model="full")
        self.simulation = sim = Simulation(cfg)
        self.model = sim.model
        self.table = sim.contact_table
        self.q0 = sim.static_equilibrium()
        self.r0 = self.table.at(0, RADIUS, 0.0)
        self.R0 = sim.wheel_radius
        self.c33 = spin_coefficient(self.model, self.q0, self.table, float(sim.track["contact"]["poisson_ratio"]))

    def linear_model(self, speed_kmh: float, creep: bool = True, creep_law: str = "kalker") -> LinearModel:
        """The linear model at ``speed_kmh`` (:func:`linearise` about the running equilibrium).

        Parameters
        ----------
        speed_kmh : float
            Vehicle speed [km/h].
        creep : bool, optional
            Include the linearised creep forces.
        creep_law : str, optional
            ``"kalker"`` (linear theory) or ``"fastsim"``.

        Returns
        -------
        LinearModel
        """
        V = _speed(speed_kmh)
        return linearise(self.model, self.q0, V, V / self.r0 - V / self.R0, self.c33, creep, creep_law)

    def modes(self, speed_kmh: float, max_hz: float = 30.0) -> ModalResult:
        """Modes below ``max_hz`` at ``speed_kmh`` (:func:`eigenmodes` of :meth:`linear_model`).

        Parameters
        ----------
        speed_kmh : float
            Vehicle speed [km/h].
        max_hz : float, optional
            Upper frequency limit [Hz].

        Returns
        -------
        ModalResult
        """
        res = eigenmodes(self.linear_model(speed_kmh), _max_hz(max_hz))
        res.speed_kmh = float(speed_kmh)
        return res

    def max_real(self, speed_kmh: float) -> float:
        """Largest real part (1/s) of the non-rigid roots at ``speed_kmh``: > 0 is linearly unstable.

        Parameters
        ----------
        speed_kmh : float
            Vehicle speed [km/h].

        Returns
        -------
        float
            max Re λ [1/s].
        """
        return eigenmodes(self.linear_model(speed_kmh), 0.0).max_real


def _speed(speed_kmh: float) -> float:
    return positive("speed (km/h)", speed_kmh) / 3.6


def _max_hz(max_hz: float) -> float:
    try:
        f = float(max_hz)
    except (TypeError, ValueError):
        raise InputError(f"max_hz must be a number (Hz), got {max_hz!r}") from None
    if not (f > 0.0) or math.isnan(f):
        raise InputError(f"max_hz must be > 0 Hz, got {max_hz!r}")
    return f


def modal_analysis(speed_kmh: float, config=None, max_hz: float = 30.0) -> ModalResult:
    """Modes below ``max_hz`` of the full model at ``speed_kmh`` on straight perfect track (module docstring);
    ``config`` a :class:`~trackdamage.config.RunConfig` choosing the vehicle and track parameter sets.

    Parameters
    ----------
    speed_kmh : float
        Vehicle speed [km/h].
    config : RunConfig, optional
        Chooses the vehicle and track parameter sets (default: the paper's).
    max_hz : float, optional
        Upper frequency limit [Hz].

    Returns
    -------
    ModalResult
    """
    _speed(speed_kmh)
    _max_hz(max_hz)
    return ModalModel(config).modes(speed_kmh, max_hz)


def linear_critical_speed(lo_kmh: float = 10.0, hi_kmh: float = 800.0, tol_kmh: float = 1.0, n_scan: int = 40,
                          config=None, modal: ModalModel | None = None) -> tuple[float, list]:
    """Lowest speed (km/h) in [lo, hi] at which the linear model has a root with Re lambda > 0, and the evaluations
    [(speed, max Re lambda), ...]: speeds lo + k (hi - lo)/n_scan scanned upward to the first unstable one, then
    bisection to ``tol_kmh`` (as :func:`trackdamage.analysis.stability.critical_speed`). InputError, naming the bound,
    if lo is already unstable or nothing up to hi is. ``modal``: a built :class:`ModalModel` (else one is built from
    ``config``).

    Parameters
    ----------
    lo_kmh, hi_kmh : float, optional
        Speed interval searched [km/h].
    tol_kmh, n_scan : float, int, optional
        As in :func:`trackdamage.analysis.stability.critical_speed`.
    config : RunConfig, optional
        Chooses the vehicle and track parameter sets (default: the paper's).
    modal : ModalModel, optional
        A built modal model (then ``config`` is not used).

    Returns
    -------
    tuple
        Critical speed [km/h] and the evaluations [(km/h, 1/s), ...].
    """
    if not (0.0 < lo_kmh < hi_kmh) or int(n_scan) < 1 or not tol_kmh > 0:
        raise InputError(f"need 0 < lo < hi, tol > 0 and n_scan >= 1, got lo={lo_kmh!r}, hi={hi_kmh!r}, "
                         f"tol={tol_kmh!r}, n_scan={n_scan!r}")
    mm = modal if modal is not None else ModalModel(config)
    evals = [(lo_kmh, mm.max_real(lo_kmh))]
    if evals[0][1] > 0.0:
        raise InputError(f"the linear model is already unstable at the lower bound {lo_kmh:g} km/h")
    step = (hi_kmh - lo_kmh) / int(n_scan)
    lo, hi = lo_kmh, None
    for k in range(1, int(n_scan) + 1):
        v = lo_kmh + k * step
        evals.append((v, mm.max_real(v)))
        if evals[-1][1] > 0.0:
            hi = v
            break
        lo = v
    if hi is None:
        raise InputError(f"the linear model is stable up to {hi_kmh:g} km/h")
    while hi - lo > tol_kmh:
        mid = 0.5 * (lo + hi)
        evals.append((mid, mm.max_real(mid)))
        if evals[-1][1] > 0.0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi), evals
