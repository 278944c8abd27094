"""Preflight: estimate the work of a run or a campaign before anything is allocated, and refuse what cannot fit.

Pure functions of a :class:`~trackdamage.config.RunConfig` (or a campaign's design) and the limits below; nothing
here integrates, builds an irregularity or a design list.

What is estimated:

* **steps** of one run, ``distance / (V dt)``, the same expression :class:`~trackdamage.simulation.Simulation` uses;
* **memory of the stored histories** of one run, exactly the arrays the integrators allocate
  (:func:`trackdamage.solver.integrator.integrate`): per step and wheel the variant's recorded outputs (full model:
  4 floats, vertical model: 2) plus the time vector, and every ``output_every`` steps the decimated state (``ndof``
  floats), its time and the variant's per-wheel outputs (full model: 13 floats per wheel, vertical model: 5), all
  float64;
* **runs** of a campaign: the product of the grid's level counts (counted, not listed) times the replicates, or the
  ``n`` of a random design, or the adaptive budget (the campaign's steps and wall time:
  :func:`trackdamage.campaign.estimate.check_campaign`, one layer up).

Limits (each can be raised: the message says how):

* :data:`DEFAULT_MAX_STEPS` steps per run (``simulate --max-steps``, ``campaign run --max-steps``, or the
  environment variable ``TRACKDAMAGE_MAX_STEPS``);
* :data:`MEMORY_FRACTION` of the machine's physical memory for the histories of one run (``simulate
  --max-memory-gb``, or ``TRACKDAMAGE_MAX_MEMORY_GB``);
* :data:`DEFAULT_MAX_RUNS` runs per campaign (``campaign run --max-runs``, or ``TRACKDAMAGE_MAX_RUNS``).

The campaign's wall time is estimated with conservative real-time factors (:data:`REAL_TIME_FACTOR`, simulated
seconds per wall second on one core) from ``benchmarks/engine.py`` (README, Performance: 2.2-2.8x for the full model,
6-8x for the vertical model at dt = 0.05 ms; the lower ends rounded down), scaled by dt.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable

from .errors import InputError
from .validation import positive

#: steps of one run above which a run is refused: 2e8 steps are 1e4 s simulated at dt = 0.05 ms, about 1.4 h of
#: wall time for the full model at its measured 2x real time, and 370 GB of full-model histories
DEFAULT_MAX_STEPS = 200_000_000
#: runs of one campaign above which it is refused (1e5 runs of the 100 m default are ~55 core-hours, full model)
DEFAULT_MAX_RUNS = 100_000
#: share of the machine's physical memory the stored histories of one run may take (the run's Dataset, summary and
#: temporaries need about as much again)
MEMORY_FRACTION = 0.5
#: simulated seconds per wall second on one core at dt = 0.05 ms (conservative: benchmarks/engine.py measured
#: 2.2-2.8x for the full model and 6-8x for the vertical model, README "Performance")
REAL_TIME_FACTOR = {"full": 2.0, "vertical": 6.0}
REAL_TIME_FACTOR_DT_MS = 0.05
#: a campaign expected to take longer than this (s) gets a warning on stderr
WARN_CAMPAIGN_SECONDS = 3600.0

ENV_MAX_STEPS = "TRACKDAMAGE_MAX_STEPS"
ENV_MAX_RUNS = "TRACKDAMAGE_MAX_RUNS"
ENV_MAX_MEMORY_GB = "TRACKDAMAGE_MAX_MEMORY_GB"

PLOT_FORMATS = (".png", ".pdf", ".svg")
NETCDF_FORMATS = (".nc",)


def _env_number(name: str) -> float | None:
    text = os.environ.get(name)
    if text is None or not text.strip():
        return None
    try:
        x = float(text)
    except ValueError:
        raise InputError(f"environment variable {name}={text!r} is not a number") from None
    if not (math.isfinite(x) and x > 0):
        raise InputError(f"environment variable {name}={text!r} must be a finite number > 0")
    return x


def max_steps(override: float | None = None) -> float:
    """The step limit of one run: ``override``, else ``$TRACKDAMAGE_MAX_STEPS``, else :data:`DEFAULT_MAX_STEPS`.

    Parameters
    ----------
    override : float, optional
        Step limit [steps].

    Returns
    -------
    float
    """
    if override is not None:
        return positive("--max-steps", override)
    return _env_number(ENV_MAX_STEPS) or DEFAULT_MAX_STEPS


def max_runs(override: float | None = None) -> float:
    """The run limit of one campaign: ``override``, else ``$TRACKDAMAGE_MAX_RUNS``, else :data:`DEFAULT_MAX_RUNS`.

    Parameters
    ----------
    override : float, optional
        Run limit [runs].

    Returns
    -------
    float
    """
    if override is not None:
        return positive("--max-runs", override)
    return _env_number(ENV_MAX_RUNS) or DEFAULT_MAX_RUNS


def physical_memory_bytes() -> float | None:
    """Physical memory of the machine (bytes) from ``os.sysconf``, or None where the OS does not say."""
    try:
        pages, size = os.sysconf("SC_PHYS_PAGES"), os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, ValueError, OSError):
        return None
    if pages <= 0 or size <= 0:
        return None
    return float(pages) * float(size)


def max_memory_bytes(override_gb: float | None = None) -> float:
    """The memory limit of one run's histories (bytes): ``override_gb``, else ``$TRACKDAMAGE_MAX_MEMORY_GB``, else
    :data:`MEMORY_FRACTION` of the physical memory (16 GB assumed if the OS does not tell).

    Parameters
    ----------
    override_gb : float, optional
        Memory limit [GB].

    Returns
    -------
    float
        Limit [bytes].
    """
    if override_gb is not None:
        return positive("--max-memory-gb", override_gb) * 1e9
    env = _env_number(ENV_MAX_MEMORY_GB)
    if env is not None:
        return env * 1e9
    ram = physical_memory_bytes()
    return MEMORY_FRACTION * (ram if ram is not None else 16e9)


def n_steps(distance_m: float, speed_kmh: float, dt_ms: float) -> float:
    """Fixed steps of one run, distance / (V dt), as a float (no overflow for absurd inputs).

    Parameters
    ----------
    distance_m : float
        Distance run [m].
    speed_kmh : float
        Vehicle speed [km/h].
    dt_ms : float
        Time step [ms].

    Returns
    -------
    float
        Number of steps.
    """
    return distance_m / (speed_kmh / 3.6) / (dt_ms * 1e-3)


def model_size(config, model: str | None = None) -> tuple[int, int]:
    """(number of DOFs, number of wheels) of the run's model (``model``, default ``config.model``), from its bodies
    alone (no contact table, no track).

    Parameters
    ----------
    config, model : RunConfig, str
        As in :func:`trackdamage.simulation.run_summary`.

    Returns
    -------
    tuple of int
    """
    from .params import load_track, load_vehicle
    from .track import build_moving_track
    from .vehicle import assemble_vehicle

    from .solver.variants import get_variant

    lateral = get_variant(model or config.model).lateral
    pv, pt = load_vehicle(config.vehicle), load_track(config.track)
    vm = assemble_vehicle(pv, lateral=lateral)
    tb, _, _ = build_moving_track(pt, vm.wheelset_x, lateral=lateral, **({"rail_crown_y": 0.75} if lateral else {}))
    return sum(len(b.dofs) for b in vm.bodies + tb), vm.n_wheels


def history_bytes(steps: float, output_every: int, ndof: int, n_wheels: int, model: str = "full") -> float:
    """Bytes of the histories one run stores (module docstring): float64 full-rate records and time vector per
    step, decimated state, time and per-wheel outputs every ``output_every`` steps.

    Parameters
    ----------
    steps : float
        Number of time steps.
    output_every : int
        Decimation of the stored state [steps].
    ndof : int
        Number of DOFs.
    n_wheels : int
        Number of wheels.
    model : str, optional
        ``"full"`` or ``"vertical"``.

    Returns
    -------
    float
        Size [bytes].
    """
    from .solver.variants import get_variant

    variant = get_variant(model)
    per_out, per_full = len(variant.outputs), len(variant.record)
    n_out = math.ceil(steps / output_every)
    return 8.0 * (n_out * (ndof + 1 + n_wheels * per_out) + steps * (n_wheels * per_full + 1))


@dataclass(frozen=True)
class RunEstimate:
    """The preflight estimate of one run."""

    steps: float
    history_bytes: float
    sim_s: float
    wall_s: float  # at the conservative real-time factor, one core


def wall_seconds(sim_s: float, model: str, dt_ms: float) -> float:
    """Expected wall time (s, one core) of ``sim_s`` simulated seconds at :data:`REAL_TIME_FACTOR` scaled by dt.

    Parameters
    ----------
    sim_s : float
        Simulated time [s].
    model : str
        ``"full"`` or ``"vertical"``.
    dt_ms : float
        Time step [ms].

    Returns
    -------
    float
        Wall time [s].
    """
    rtf = REAL_TIME_FACTOR.get(model, min(REAL_TIME_FACTOR.values()))  # a new variant: the slowest known
    return sim_s / rtf * (REAL_TIME_FACTOR_DT_MS / dt_ms)


def _fmt_dist(d: float) -> str:
    return f"{d:.3g} m"


def check_steps(distance_m: float, speed_kmh: float, dt_ms: float, limit: float | None = None,
                option: str = "--max-steps") -> float:
    """The steps of a run; InputError naming distance, speed, dt, the steps and the limit if they exceed it.

    Parameters
    ----------
    distance_m, speed_kmh, dt_ms : float
        As in :func:`n_steps` (units there).
    limit : float, optional
        Step limit; default :func:`max_steps`.
    option : str, optional
        Command-line option named in the message.

    Returns
    -------
    float
        Number of steps.
    """
    limit = max_steps(limit)
    steps = n_steps(distance_m, speed_kmh, dt_ms)
    if not steps <= limit:
        raise InputError(
            f"distance {_fmt_dist(distance_m)} at {speed_kmh:.3g} km/h and dt {dt_ms:.3g} ms is {steps:.3g} steps; "
            f"the limit is {limit:.3g} steps (set {option} to raise it)")
    return steps


def check_run(config, max_steps_: float | None = None, max_memory_gb: float | None = None,
              model: str | None = None) -> RunEstimate:
    """Estimate one run of ``model`` (default ``config.model``) and refuse it (InputError, one line) if its steps or
    its histories' memory exceed the limits. The step check is arithmetic only; the memory check builds the bodies
    (milliseconds).

    Parameters
    ----------
    config, model : RunConfig, str
        As in :func:`trackdamage.simulation.run_summary`.
    max_steps_ : float, optional
        Step limit.
    max_memory_gb : float, optional
        Memory limit [GB].

    Returns
    -------
    RunEstimate
    """
    model = model or config.model
    steps = check_steps(config.distance_m, config.speed_kmh, config.dt_ms, max_steps_)
    check_geometry(config)
    ndof, nw = model_size(config, model)
    nbytes = history_bytes(steps, config.output_every, ndof, nw, model)
    limit = max_memory_bytes(max_memory_gb)
    if nbytes > limit:
        raise InputError(
            f"{steps:.3g} steps ({_fmt_dist(config.distance_m)} at {config.speed_kmh:.3g} km/h, dt "
            f"{config.dt_ms:.3g} ms, output_every {config.output_every}) store {nbytes / 1e9:.3g} GB of histories; "
            f"the limit is {limit / 1e9:.3g} GB ({MEMORY_FRACTION:.0%} of this machine's memory; set "
            f"--max-memory-gb or {ENV_MAX_MEMORY_GB} to raise it, or a larger output_every / shorter distance)")
    sim_s = config.distance_m / (config.speed_kmh / 3.6)
    return RunEstimate(steps, nbytes, sim_s, wall_seconds(sim_s, model, config.dt_ms))


def check_geometry(config) -> None:
    """The physical ranges of the run's wheel and track (:mod:`trackdamage.contact.nominal`): wheel radius, static
    wheel load, and a gauge that keeps the centred wheelset's running contact on the tread; InputError otherwise.
    (Engine II places its wheels at the nominal 1360 mm flange back spacing, :data:`trackdamage.constants.
    FLANGE_BACK_SPACING`.)

    Parameters
    ----------
    config : RunConfig
        The run configuration.
    """
    from .constants import FLANGE_BACK_SPACING, GRAVITY
    from .contact.geometry import track_pair
    from .contact.nominal import check_running_contact, check_wheel_load, check_wheel_radius
    from .params import load_track, load_vehicle
    from .vehicle import assemble_vehicle

    pv, pt = load_vehicle(config.vehicle), load_track(config.track)
    where = f"vehicle {config.vehicle}"
    try:
        R0 = check_wheel_radius(pv["wheelset"]["wheel_radius"])
        check_wheel_load(assemble_vehicle(pv).static_wheel_load(GRAVITY))
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None
    c = pt["contact"]
    pair = track_pair(c["wheel_profile"], c["rail_profile"], float(c["inclination"]), float(pv["wheelset"]["gauge"]),
                      FLANGE_BACK_SPACING, R0)
    try:
        check_running_contact(pair)
    except InputError as exc:
        raise InputError(f"{where} on track {config.track}: {exc}") from None


# --- paths ------------------------------------------------------------------------------------------------------
def check_output_path(path: str | Path, formats: Iterable[str], option: str) -> Path:
    """Refuse, before any work, an output path with an unknown extension, an existing directory in its place or a
    nearest existing ancestor that is not a writable directory. Missing parent directories are allowed (they are
    created when the file is written).

    Parameters
    ----------
    path : str or pathlib.Path
        The output file.
    formats : iterable of str
        Allowed suffixes (e.g. ``".nc"``).
    option : str
        Command-line option named in the message.

    Returns
    -------
    pathlib.Path
    """
    p = Path(path)
    formats = tuple(formats)
    if p.suffix.lower() not in formats:
        raise InputError(f"{option} {str(p)!r}: unknown format {p.suffix or '(none)'!r}; use {', '.join(formats)}")
    if p.is_dir():
        raise InputError(f"{option} {str(p)!r} is a directory; give a file name")
    anc = p.parent if str(p.parent) else Path(".")
    while not anc.exists() and anc != anc.parent:
        anc = anc.parent
    if not anc.is_dir():
        raise InputError(f"{option} {str(p)!r}: {str(anc)!r} is not a directory")
    if not os.access(anc, os.W_OK | os.X_OK):
        raise InputError(f"{option} {str(p)!r}: directory {str(anc)!r} is not writable")
    if p.exists() and not os.access(p, os.W_OK):
        raise InputError(f"{option} {str(p)!r}: the file exists and is not writable")
    return p


# --- campaigns --------------------------------------------------------------------------------------------------
def campaign_run_count(cfg) -> int:
    """Runs of a campaign, counted without building the design: design points (grid: product of the level counts;
    uniform/lhs: n; list: its length; adaptive: the budget) times the replicates, plus the baseline's replicates
    (counted as if it were not a design point: an upper bound by at most ``replicates``).

    Parameters
    ----------
    cfg : CampaignConfig
        The campaign configuration.

    Returns
    -------
    int
    """
    kind = cfg.design.kind
    if kind == "grid":
        points = math.prod(cfg.vary[a].n_levels() for a in cfg.axes)
    elif kind in ("uniform", "lhs"):
        points = cfg.design.n or 0
    elif kind == "list":
        points = len(cfg.design.points or ())
    else:  # adaptive: at most its budget; without one, the candidate grid
        points = cfg.design.budget or math.prod(cfg.vary[a].n_levels() for a in cfg.axes)
    return int((points + 1) * cfg.replicates)


def check_run_count(n: int, limit: float | None = None, what: str = "the campaign's design") -> int:
    """Refuse ``n`` runs above the limit (InputError naming both and the option).

    Parameters
    ----------
    n : int
        Number of runs.
    limit : float, optional
        Run limit; default :func:`max_runs`.
    what : str, optional
        What the runs are, for the message.

    Returns
    -------
    int
    """
    limit = max_runs(limit)
    if n > limit:
        raise InputError(f"{what} makes {n:.3g} runs; the limit is {limit:.3g} runs (set --max-runs to raise it, "
                         f"or use a coarser grid step / fewer levels)")
    return n
