"""Helpers of the ``full`` variant that read its state: the loaded gauge, why a wheel left the contact table, and
the slots of a hand-built rig for plain rolling."""

from __future__ import annotations

import numpy as np

#: height of the gauge measuring point below the running surface (EN 13848-1: 14 mm)
GAUGE_POINT_DEPTH = 0.014


def dynamic_gauge_change(model, q: np.ndarray, wheel: int):
    """Change of the track gauge (m, + = wider) at the wheelset of wheel index ``wheel``, from the lateral and roll
    DOFs of its two rails: the lateral displacement of each rail's gauge point, ``GAUGE_POINT_DEPTH`` below the crown
    (EN 13848-1), outward; a small roll phi about the rail's CoG moves a point at height h above the CoG by -h phi
    laterally (rigid rotation). Irregularities (the geometry seen by the wheel) are not included.

    Parameters
    ----------
    model : Model
        A model of the ``full`` variant.
    q : ndarray
        One state (a float is returned) or a stack of states along the first axis (one value per state), m and rad.
    wheel : int
        Index of a wheel of the wheelset.
    """
    h = model.get("RAIL_EZ") - GAUGE_POINT_DEPTH
    ws = model.wheel_int(wheel, "Y")
    out = 0.0
    for w in range(len(model.wheels)):
        if model.wheel_int(w, "Y") != ws:
            continue
        ir = model.wheel_int(w, "RAILROLL")
        y_gauge = q[..., model.wheel_int(w, "RAILY")] - (h * q[..., ir] if ir >= 0 else 0.0)
        out = out + model.wheel_float(w, "SIGMA") * y_gauge
    return float(out) if np.ndim(out) == 0 else np.asarray(out)


def wheel_outputs(model, q: np.ndarray, v: np.ndarray, t: float, pure_python: bool = False) -> np.ndarray:
    """The variant's per-wheel outputs (nw, NOUT) in state (q, v) at time t (one right-hand-side evaluation).

    Parameters
    ----------
    model : Model
        A model of the ``full`` variant.
    q : numpy.ndarray
        Generalised coordinates [m or rad].
    v : numpy.ndarray
        Generalised velocities [m/s or rad/s].
    t : float
        Time [s].
    pure_python : bool, optional
        Use the pure-Python twin of the kernel.

    Returns
    -------
    numpy.ndarray
        (nw, NOUT) outputs (SI units).
    """
    kern = model.variant.kernel(pure_python)
    wout = np.zeros((len(model.wheels), len(model.variant.outputs)))
    kern.rhs(np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(v, dtype=float), float(t),
             *model.kernel_args(), np.empty(model.ndof), wout, model.new_hold(), False)
    return wout


def table_exit_cause(model, q: np.ndarray, v: np.ndarray, t: float, history: np.ndarray | None = None,
                     dt: float = 0.0, pure_python: bool = False) -> str:
    """One-line diagnosis when a wheel leaves the contact table in state (q, v) at time t (``history``: the per-step
    Q, Y of every wheel up to the previous step, rows of ``Histories.full`` at t = i dt, for the Y/Q just
    before: at the last step where the wheel was loaded, since a climbing wheel is often airborne at the end).

    The table's lateral shift s is W's shift from the rail crown toward the field side (:mod:`.full`), so the
    contact point moves on the wheel toward the flange as s grows. Beyond its upper end (16 mm for S1002/60E2,
    the wheel lifted some 16 mm, past the steepest flank) the wheel is climbing its flange: (a) flange climb.
    Below its lower end the rail has moved out from under the tread toward the field side (the contact point
    toward the tread's field-side end): (b) wheel drop between the rails (gauge spread) if the partner wheel on the
    same axle is not in flange contact, else (c) unstable running (hunting) or a lateral excursion under flange load.
    The values are the kernel's own outputs in that state (tables clamped at their edge).

    Parameters
    ----------
    model, q, v, t : Model, numpy.ndarray, numpy.ndarray, float
        As in :func:`wheel_outputs` (units there).
    history : numpy.ndarray, optional
        Per-step wheel forces Q, Y up to the previous step [N].
    dt : float, optional
        Time step [s].
    pure_python : bool, optional
        Use the pure-Python twin of the kernel.

    Returns
    -------
    str
    """
    var = model.variant
    nw = len(model.wheels)
    wout = wheel_outputs(model, q, v, t, pure_python)
    s0 = model.get("TAB_S0")
    s_hi = s0 + (model.get("NTAB") - 1) * model.get("TAB_DS")
    s = wout[:, var.outputs.index("S")]
    excess = np.maximum(s - s_hi, s0 - s)
    w = int(np.argmax(excess))
    name = model.wheel_names[w]
    wheelset = model.wheels[w].wheelset
    partner = [p for p in range(nw) if p != w and model.wheels[p].wheelset == wheelset]
    gauge = dynamic_gauge_change(model, q, w) * 1e3

    def y_over_q(k: int) -> str:
        loaded = np.nonzero(history[:, k, 0] > 0.0)[0] if history is not None else np.zeros(0, dtype=int)
        if loaded.size == 0:
            return "Y/Q n/a (wheel never loaded)"
        i = int(loaded[-1])
        when = "just before" if i == len(history) - 1 else f"at t = {i * dt:.4f} s, its last contact"
        recent = history[max(0, i - int(round(0.1 / dt)) if dt > 0 else i):i + 1, k]
        peak = np.max(np.where(recent[:, 0] > 0.0, recent[:, 1] / np.maximum(recent[:, 0], 1e-30), -np.inf))
        return f"Y/Q = {history[i, k, 1] / history[i, k, 0]:.2f} {when} (max {peak:.2f} over the 0.1 s before)"

    where = f"wheel {name} ({wheelset}) at lateral shift {s[w] * 1e3:+.2f} mm"
    if s[w] > s_hi:
        return (f"flange climb: {where}, beyond the contact table's flange-tip end ({s_hi * 1e3:+.1f} mm; the wheel "
                f"rode up its flange), {y_over_q(w)} - check the lateral forces and the angle of attack")
    flanging = [p for p in partner if wout[p, var.outputs.index("NFL")] > 0.0]
    if not flanging:
        pn = ", ".join(model.wheel_names[p] for p in partner) or "none"
        return (f"wheel drop between the rails (gauge spread): {where}, its rail moved out from under the tread "
                f"beyond the table's field-side end ({s0 * 1e3:+.1f} mm), partner {pn} not in flange contact; "
                f"dynamic gauge of {wheelset} {gauge:+.1f} mm - check the track's lateral stiffness")
    p = flanging[0]
    return (f"unstable running (hunting) or a lateral excursion under flange load: {where}, beyond the table's "
            f"field-side end ({s0 * 1e3:+.1f} mm) while its partner {model.wheel_names[p]} is in flange contact "
            f"({y_over_q(p)}); dynamic gauge of {wheelset} {gauge:+.1f} mm - check the speed and suspension")


def set_plain_running(model, speed: float, wheel_radius: float, friction: float, shear_modulus: float,
                      fastsim_cells: int = 8, contact_damping: float = 1e4, max_penetration: float = 2e-3) -> None:
    """Set the slots of a hand-built ``full`` model (a reduced test rig, not a :class:`~trackdamage.Simulation`) for
    rolling on perfect track without a defect: FASTSIM with ``fastsim_cells`` squared cells and the elliptical
    traction bound, creep on, a zero layout table.

    Parameters
    ----------
    model : Model
        A hand-built model of the ``full`` variant.
    speed : float
        Forward speed (m/s).
    wheel_radius : float
        Nominal rolling radius (m).
    friction : float
        Friction coefficient.
    shear_modulus : float
        Shear modulus (Pa).
    fastsim_cells : int
        FASTSIM cells along and across.
    contact_damping : float
        Contact damping (N s/m).
    max_penetration : float
        Runaway penetration limit (m).
    """
    model.set(V=speed, R0=wheel_radius, CC=contact_damping, G=shear_modulus, MU=friction, DMAX=max_penetration,
              NX=int(fastsim_cells), NY=int(fastsim_cells), ELLIPTIC=1, CREEP_ON=1, NIRR=2, IRR_DS=1.0)
    model.layout = np.zeros((len(model.variant.layout_rows), 2))


__all__ = ["GAUGE_POINT_DEPTH", "dynamic_gauge_change", "set_plain_running", "table_exit_cause", "wheel_outputs"]
