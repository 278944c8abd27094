"""What the solver hands to the post-processing layer: the run's time histories and the context to read them.

The integrator knows nothing about damage: it returns a :class:`Histories` (decimated states and wheel outputs, and a
few wheel quantities recorded at every step), and the caller describes the run in a :class:`RunContext`.
:func:`trackdamage.postprocess.summary.summarize` and :func:`trackdamage.postprocess.dataset.to_dataset` read only
these two.

Wheel output columns (``outputs``, decimated every ``config.output_every`` steps) and the per-step record
(``record``), by model:

* full model (engine II, :mod:`trackdamage.solver.kernel_lateral`): :data:`FULL_OUTPUTS` and :data:`FULL_RECORD`;
  Q = vertical component of the total wheel-rail force (both contact zones), Y = lateral force of the wheel on its
  rail (+ toward the field side, the EN 14363 sign), Fx/Fy creep forces, xi/eta/phi tread creepages, delta tread
  approach, shift = lateral shift relative to the rail, N_flange/N = flange-zone and total normal force;
* vertical model (engine I, :mod:`trackdamage.solver.kernel`): :data:`VERTICAL_OUTPUTS` and
  :data:`VERTICAL_RECORD`; Q = the wheel-rail normal force, tgamma = |Fx xi|.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Optional

import numpy as np

from ..errors import InputError

if TYPE_CHECKING:  # pragma: no cover
    from ..config import RunConfig

#: decimated wheel outputs of the full model, in the kernel's column order (kernel_lateral O_Q ... O_N)
FULL_OUTPUTS = ("Q", "Y", "tgamma", "tgamma_nospin", "Fx", "Fy", "xi", "eta", "phi", "delta", "shift", "N_flange", "N")
#: per-step record of the full model
FULL_RECORD = ("Q", "Y", "tgamma", "tgamma_nospin")
#: decimated wheel outputs of the vertical model (Q is the normal force, tgamma = |Fx xi|)
VERTICAL_OUTPUTS = ("Q", "tgamma", "Fx", "xi", "delta")
#: per-step record of the vertical model
VERTICAL_RECORD = ("Q", "tgamma")
#: model -> (outputs, record)
COLUMNS = {"full": (FULL_OUTPUTS, FULL_RECORD), "vertical": (VERTICAL_OUTPUTS, VERTICAL_RECORD)}
#: DOF kinds measured in radians; every other DOF kind is a displacement in metres
ANGULAR_DOFS = ("roll", "pitch", "yaw", "spin")


def dof_units(kinds) -> list[str]:
    """Unit of each generalised coordinate from its DOF kind: "rad" for roll, pitch, yaw, spin, else "m".

    Parameters
    ----------
    kinds : iterable of str
        DOF kinds in DOF order (``x``, ``y``, ``z``, ``roll``, ...; :class:`trackdamage.solver.system.DofMap`).

    Returns
    -------
    list of str
        "rad" or "m" per DOF.
    """
    return ["rad" if d in ANGULAR_DOFS else "m" for d in kinds]


@dataclass
class Histories:
    """Time histories of one run (SI units).

    Parameters
    ----------
    t : ndarray, shape (n_out,)
        Decimated sample times (s).
    q : ndarray, shape (n_out, ndof)
        Generalised coordinates at ``t`` (m, rad).
    w : ndarray, shape (n_out, nw, len(outputs))
        Decimated wheel outputs (N, 1, 1/m, m, J/m; module docstring).
    outputs : tuple of str
        Names of the columns of ``w``.
    t_full : ndarray, shape (n_steps,)
        Time of every step (s).
    full : ndarray, shape (n_steps, nw, len(record))
        Wheel quantities recorded at every step.
    record : tuple of str
        Names of the columns of ``full``.
    """

    t: np.ndarray
    q: np.ndarray
    w: np.ndarray
    outputs: tuple[str, ...]
    t_full: np.ndarray
    full: np.ndarray
    record: tuple[str, ...]

    def output(self, name: str) -> np.ndarray:
        """Decimated wheel output ``name`` (one of ``outputs``), shape (n_out, nw), SI units."""
        return self.w[:, :, _column(name, self.outputs, "output")]

    def recorded(self, name: str) -> np.ndarray:
        """Per-step wheel quantity ``name`` (one of ``record``), shape (n_steps, nw), SI units."""
        return self.full[:, :, _column(name, self.record, "recorded quantity")]


def _column(name: str, names: tuple[str, ...], what: str) -> int:
    if name not in names:
        raise InputError(f"unknown {what} {name!r}: the histories hold {', '.join(names)}")
    return names.index(name)


@dataclass
class RunContext:
    """Everything the post-processing needs to know about a run besides its histories (SI units).

    Parameters
    ----------
    model : str
        "full" (engine II) or "vertical" (engine I).
    config : RunConfig
        The run's configuration (its inputs are echoed in the summary).
    wheel_names : list of str
        Wheel names in wheel order ("1L", "1R", ...).
    wheelsets : list of (int, int)
        (left wheel index, right wheel index) of every wheelset, in wheelset order.
    wheelset_names : list of str
        Wheelset names in wheelset order ("wheelset1", ...).
    wheel_index : int
        Index of the evaluated wheel (``config.wheel``).
    healthy_wheel_index : int
        Index of the other wheel of the same wheelset.
    dt : float
        Time step (s).
    speed : float
        Forward speed (m/s).
    wheel_radius : float
        Nominal wheel radius (m).
    settling : float
        Settling distance (m); the evaluation window starts there.
    static_wheel_load : float
        Static wheel load (N).
    axle_torque : float
        Axle torque of the run (N m; + traction).
    n_steps : int
        Number of time steps integrated.
    q_static : ndarray, shape (ndof,)
        Static equilibrium (m, rad).
    dof_labels : list of str
        "body.kind" label of every DOF.
    dof_units : list of str
        Unit of every DOF (:func:`dof_units`).
    gauge_change : callable or None
        Rows of q, shape (r, ndof) -> loaded-gauge change (m, + = wider), shape (r, n_wheelsets); None for the
        vertical model.
    engine_version : str
        Engine version label.
    """

    model: str
    config: "RunConfig"
    wheel_names: list
    wheelsets: list
    wheelset_names: list
    wheel_index: int
    healthy_wheel_index: int
    dt: float
    speed: float
    wheel_radius: float
    settling: float
    static_wheel_load: float
    axle_torque: float
    n_steps: int
    q_static: np.ndarray
    dof_labels: list
    dof_units: list
    gauge_change: Optional[Callable[[np.ndarray], np.ndarray]]
    engine_version: str

    def __post_init__(self) -> None:
        if self.model not in COLUMNS:
            raise InputError(f"model must be one of {', '.join(COLUMNS)}, got {self.model!r}")
        if self.model == "full" and self.gauge_change is None:
            raise InputError("the full model's RunContext needs gauge_change (rows of q -> gauge change per wheelset)")

    @property
    def wheel(self) -> str:
        """Name of the evaluated wheel."""
        return self.wheel_names[self.wheel_index]

    @property
    def healthy_wheel(self) -> str:
        """Name of the other wheel of the evaluated wheel's wheelset."""
        return self.wheel_names[self.healthy_wheel_index]


__all__ = ["Histories", "RunContext", "dof_units", "FULL_OUTPUTS", "FULL_RECORD", "VERTICAL_OUTPUTS",
           "VERTICAL_RECORD", "COLUMNS", "ANGULAR_DOFS"]
