"""The one static-equilibrium solver for every model variant.

At rest under gravity alone: no creep, no irregularity, no wheel defect, no drive torque, bump stops open. Damped
Newton iteration on the generalised force r(q) = M a(q) of the variant's own right-hand side, with a central-
difference Jacobian (so a new variant needs no tangent of its own) and least squares for the force-free rigid modes
(the whole vehicle's x, the wheelset spins), which carry no static load and stay at 0 (Nocedal & Wright, *Numerical
Optimization*, 2nd ed., Springer 2006, ch. 11: line-search Newton on the residual norm).
"""

from __future__ import annotations

import numpy as np

from ..errors import SimulationError
from . import stepper
from .model import Model
from .system import elongations

#: convergence: the largest Newton step (m or rad)
TOLERANCE = 1e-10
#: central-difference step of the Jacobian (m or rad)
JACOBIAN_STEP = 1e-8


def static_residual(model: Model, q: np.ndarray, pure_python: bool = False) -> np.ndarray:
    """Generalised force (N or N m) at rest in configuration ``q`` with the model's current slots (zero at static
    equilibrium).

    Parameters
    ----------
    model : Model
        The configured model.
    q : numpy.ndarray
        Generalised coordinates (ndof,) [m or rad].
    pure_python : bool, optional
        Use the pure-Python twins of the kernel and the stepper.

    Returns
    -------
    numpy.ndarray
        (ndof,) generalised forces [N or N m].
    """
    kern = model.variant.kernel(pure_python)
    step = stepper if not pure_python else _pure_stepper()
    out = np.empty(model.ndof)
    wout = np.zeros((len(model.wheels), len(model.variant.outputs)))
    step.evaluate(kern.rhs, np.ascontiguousarray(q, dtype=float), *model.kernel_args(), model.new_hold(), out, wout)
    return out / model.minv


def static_jacobian(model: Model, q: np.ndarray, pure_python: bool = False) -> np.ndarray:
    """Central-difference Jacobian (N/m, N m/rad, ...) of :func:`static_residual` at ``q``, step
    :data:`JACOBIAN_STEP`, computed in one compiled call (:func:`trackdamage.solver.stepper.static_jacobian`)."""
    kern = model.variant.kernel(pure_python)
    step = stepper if not pure_python else _pure_stepper()
    J = np.empty((model.ndof, model.ndof))
    wout = np.zeros((len(model.wheels), len(model.variant.outputs)))
    step.static_jacobian(kern.rhs, np.ascontiguousarray(q, dtype=float), JACOBIAN_STEP, *model.kernel_args(),
                         model.new_hold(), J, wout)
    return J


def _pure_stepper():
    from .reference import pure_python_kernel

    return pure_python_kernel("stepper")


class _AtRest:
    """Context: the model switched to the static case (module docstring), restored on exit."""

    def __init__(self, model: Model):
        self.m = model

    def __enter__(self):
        m = self.m
        self.saved = (m.elements.bump_stiffness.copy(), m.layout, m.get("DEFECTS_ON"), m.get("RAMP_T"), m.fext,
                      m.get("CREEP_ON"))
        m.elements.bump_stiffness[:] = 0.0
        m.layout = np.zeros_like(m.layout)
        m.set(DEFECTS_ON=0, RAMP_T=0.0, CREEP_ON=0)
        m.fext = m.fgravity
        return m

    def __exit__(self, *exc):
        m = self.m
        m.elements.bump_stiffness[:] = self.saved[0]
        m.layout = self.saved[1]
        m.set(DEFECTS_ON=self.saved[2], RAMP_T=self.saved[3], CREEP_ON=self.saved[5])
        m.fext = self.saved[4]
        return False


def static_equilibrium(model: Model, tol: float = TOLERANCE, max_iter: int = 60) -> np.ndarray:
    """Static equilibrium configuration q (m, rad) of ``model`` (module docstring); sets the force elements'
    bump-stop reference elongations to their static values.

    Parameters
    ----------
    model : Model
        The assembled, configured model.
    tol : float
        Convergence threshold on the largest Newton step (m or rad).
    max_iter : int
        Newton iterations before SimulationError.
    """
    with _AtRest(model):
        n = model.ndof
        q = np.zeros(n)
        for w in range(len(model.wheels)):  # every contact slightly closed to start
            q[model.wheel_int(w, "Z")] = -1e-5
        scale = np.max(np.abs(model.fext))
        for _ in range(max_iter):
            r = static_residual(model, q)
            J = static_jacobian(model, q)
            step = np.linalg.lstsq(J, -r, rcond=1e-12)[0]
            lam = 1.0
            rn0 = np.linalg.norm(r)
            for _k in range(30):
                qn = q + lam * step
                if np.linalg.norm(static_residual(model, qn)) < rn0 or lam < 1e-3:
                    break
                lam *= 0.5
            q = qn
            if np.max(np.abs(lam * step)) < tol:
                break
        else:
            raise SimulationError(f"static equilibrium ({model.variant.name} model) did not converge")
        r = static_residual(model, q)
        if np.max(np.abs(r)) > 1e-3 * scale:
            raise SimulationError(f"static equilibrium residual too large ({np.max(np.abs(r)):.3g} N)")
        model.elements.reference[:] = elongations(model.elements, q)  # bump stops measure from the static elongation
        return q


__all__ = ["JACOBIAN_STEP", "TOLERANCE", "static_equilibrium", "static_residual"]
