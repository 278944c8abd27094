"""Running stability (hunting) of the full model on straight, perfect track: decay of a lateral perturbation.

Method (the usual numerical one, e.g. Polach 2006 "On non-linear methods of bogie stability assessment using
computer simulations", Proc. IMechE F 220; EN 14363's on-track criterion is a sliding RMS of the track-shift force,
not reproduced here): at constant speed on a track without irregularities, displace every wheelset, both bogies and
the carbody laterally by ``amplitude`` at t = 0 and integrate. The measure is the ratio

    decay = max |y_rel| over the last quarter of the run / max |y_rel| over the second quarter

of the lateral shift of the leading wheelset relative to its rails (the contact-table argument, which removes the
static gauge spreading). decay < 1: the perturbation dies out (stable); decay >= 1: sustained or growing
oscillation (hunting, or a limit cycle). :func:`critical_speed` finds the lowest speed at which decay crosses 1
(scan, then bisection).
"""

from __future__ import annotations

import numpy as np

from ..config import RunConfig
from ..errors import InputError, SimulationError

__all__ = ["lateral_decay", "critical_speed", "perturbed_bodies"]


def perturbed_bodies(vehicle: dict) -> tuple[str, ...]:
    """The bodies a stability study displaces laterally: the lateral model's ``lateral_bodies`` of ``vehicle``.

    Parameters
    ----------
    vehicle : dict
        Validated vehicle parameter set (:func:`trackdamage.params.load_vehicle`).
    """
    from ..vehicle import assemble_vehicle

    return assemble_vehicle(vehicle, lateral=True).lateral_bodies


def lateral_decay(speed_kmh: float, distance_m: float = 120.0, amplitude: float = 0.004,
                  track: str = "ye2021_moving_track", vehicle: str = "ye2021_bobo_locomotive") -> float:
    """Decay ratio (module docstring) of a lateral perturbation at ``speed_kmh``; a derailment or a wheel leaving
    the contact table counts as unstable (returns inf).

    Parameters
    ----------
    speed_kmh : float
        Running speed (km/h).
    distance_m : float
        Length of the run (m), > 20.
    amplitude : float
        Initial lateral displacement of every perturbed body (m).
    track, vehicle : str
        Parameter sets (shipped names or TOML paths).
    """
    from ..simulation import Simulation

    if not distance_m > 20.0:
        raise InputError(f"distance_m must exceed 20 m, got {distance_m!r}")
    cfg = RunConfig(speed_kmh=speed_kmh, flat_length_mm=0.0, distance_m=distance_m, irregularity="none",
                    output_every=20, track=track, vehicle=vehicle)
    sim = Simulation(cfg)
    sim.settling = 0.0  # the perturbation starts at t = 0; the whole run is evaluated
    try:
        res = sim.run(perturbation={f"{b}.y": amplitude for b in perturbed_bodies(sim.vehicle)})
    except SimulationError:
        return float("inf")
    s = res.histories.output("shift")[:, 0]
    y = s - np.median(s[len(s) // 2:])
    n = len(y)
    second = np.max(np.abs(y[n // 4: n // 2]))
    last = np.max(np.abs(y[3 * n // 4:]))
    return float(last / max(second, 1e-9))


def critical_speed(lo_kmh: float, hi_kmh: float, tol_kmh: float = 5.0, n_scan: int = 10, **kw
                   ) -> tuple[float, list]:
    """The lowest speed (km/h) in [lo, hi] where :func:`lateral_decay` reaches 1; returns (speed, evaluations).

    The decay ratio need not be monotonic in speed (a stable window above a first unstable range is common with
    non-linear contact), so plain bisection between lo and hi can jump over the first instability: the speeds
    lo + k (hi - lo) / n_scan are scanned upward to the first unstable one, then the interval below it is bisected to
    ``tol_kmh``. ``lo`` must be stable and some scanned speed unstable (else InputError naming which); ``kw`` go to
    :func:`lateral_decay` (e.g. ``distance_m``, ``track``); evaluations = [(speed, decay), ...] in order.

    Parameters
    ----------
    lo_kmh, hi_kmh : float
        Speed interval searched [km/h]; ``lo_kmh`` must be stable.
    tol_kmh : float, optional
        Bisection tolerance [km/h].
    n_scan : int, optional
        Number of scan intervals.
    **kw
        Passed to :func:`lateral_decay` (``distance_m`` [m], ``amplitude`` [m], ``track``, ``vehicle``).

    Returns
    -------
    tuple
        Critical speed [km/h] and the evaluations [(km/h, decay ratio), ...].
    """
    if not (0.0 < lo_kmh < hi_kmh) or int(n_scan) < 1:
        raise InputError(f"need 0 < lo < hi and n_scan >= 1, got lo={lo_kmh!r}, hi={hi_kmh!r}, n_scan={n_scan!r}")
    evals = []
    d_lo = lateral_decay(lo_kmh, **kw)
    evals.append((lo_kmh, d_lo))
    if d_lo >= 1.0:
        raise InputError(f"the vehicle is already unstable at the lower bound {lo_kmh:g} km/h (decay {d_lo:.3g})")
    base = lo_kmh
    step = (hi_kmh - lo_kmh) / int(n_scan)
    for k in range(1, int(n_scan) + 1):
        v = base + k * step
        d = lateral_decay(v, **kw)
        evals.append((v, d))
        if d >= 1.0:
            hi_kmh = v
            break
        lo_kmh = v
    else:
        raise InputError(f"no instability up to {hi_kmh:g} km/h (decay {evals[-1][1]:.3g})")
    while hi_kmh - lo_kmh > tol_kmh:
        mid = 0.5 * (lo_kmh + hi_kmh)
        d = lateral_decay(mid, **kw)
        evals.append((mid, d))
        if d < 1.0:
            lo_kmh = mid
        else:
            hi_kmh = mid
    return 0.5 * (lo_kmh + hi_kmh), evals
