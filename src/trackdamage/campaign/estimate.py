"""Preflight of a whole campaign: count its runs, check every design point's steps, estimate its wall time.

The campaign half of :mod:`trackdamage.preflight` (limits, step and memory estimates of one run), kept in the
campaign package because it builds design points (:func:`trackdamage.campaign.design.design_points`), so that the
run-level preflight, which :class:`~trackdamage.simulation.Simulation` calls, imports nothing from the campaigns.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any

from ..errors import InputError
from ..preflight import (
    ENV_MAX_MEMORY_GB,
    MEMORY_FRACTION,
    REAL_TIME_FACTOR,
    WARN_CAMPAIGN_SECONDS,
    campaign_run_count,
    check_run_count,
    check_steps,
    history_bytes,
    max_memory_bytes,
    model_size,
    wall_seconds,
)

__all__ = ["CampaignEstimate", "check_campaign", "campaign_warning"]


@dataclass(frozen=True)
class CampaignEstimate:
    """The preflight estimate of a campaign."""

    runs: int
    max_steps: float
    sim_s: float
    wall_s: float  # over ``workers`` cores
    workers: int


def check_campaign(cfg, workers: int | None = None, max_steps_: float | None = None,
                   max_runs_: float | None = None, simulate: bool = True) -> CampaignEstimate:
    """Count a campaign's runs (refused above the run limit before any list is built), then, for a simulated
    campaign, check every design point's steps against the step limit and estimate the wall time over ``workers``
    cores (default: all) at :data:`~trackdamage.preflight.REAL_TIME_FACTOR`.

    Parameters
    ----------
    cfg : CampaignConfig
        The campaign configuration.
    workers : int, optional
        Number of cores; default all.
    max_steps_ : float, optional
        Step limit per run.
    max_runs_ : float, optional
        Run limit.
    simulate : bool, optional
        The campaign runs the engine (check steps and estimate the time).

    Returns
    -------
    CampaignEstimate
    """
    from .design import design_points

    n = check_run_count(campaign_run_count(cfg), max_runs_)
    workers = max(1, workers or os.cpu_count() or 1)
    if not simulate:
        return CampaignEstimate(n, 0.0, 0.0, 0.0, workers)
    base = cfg.base_run().model_dump()
    kind = cfg.design.kind
    # grid and list: every point (cheap once counted); random and adaptive designs: the corners and centre of the box
    points = design_points(cfg) if kind in ("grid", "list") else design_points(cfg, kind="grid-corners")
    worst, sim_sum, wall_sum = 0.0, 0.0, 0.0
    for p in points + [dict(cfg.baseline)]:
        r: dict[str, Any] = {**base, **p}
        try:
            d, v, dt = float(r["distance_m"]), float(r["speed_kmh"]), float(r["dt_ms"])
        except (TypeError, ValueError):
            continue  # RunConfig validation reports it with the point
        steps = check_steps(d, v, dt, max_steps_)
        worst = max(worst, steps)
        sim = d / (v / 3.6)
        sim_sum += sim
        wall_sum += wall_seconds(sim, str(r.get("model", "full")), dt)
    sim_total, wall_total = sim_sum, wall_sum
    # the longest run on every worker at once must fit in memory (checked once more by each run)
    rc = cfg.base_run()
    ndof, nw = model_size(rc)
    concurrent = min(workers, n)
    nbytes = history_bytes(worst, rc.output_every, ndof, nw, rc.model) * concurrent
    limit = max_memory_bytes()
    if nbytes > limit:
        raise InputError(
            f"the longest run ({worst:.3g} steps) on {concurrent} worker(s) at once stores {nbytes / 1e9:.3g} GB of "
            f"histories; the limit is {limit / 1e9:.3g} GB ({MEMORY_FRACTION:.0%} of this machine's memory; set "
            f"{ENV_MAX_MEMORY_GB} to raise it, or use fewer --workers, a larger output_every or a shorter distance)")
    scale = n / max(len(points) + 1, 1)  # grid, list: the replicates; otherwise the runs over the box points used
    return CampaignEstimate(n, worst, sim_total * scale, wall_total * scale / workers, workers)


def campaign_warning(est: CampaignEstimate) -> str | None:
    """One line for stderr when the campaign is expected to take more than :data:`WARN_CAMPAIGN_SECONDS`.

    Parameters
    ----------
    est : CampaignEstimate
        The estimate of :func:`check_campaign`.

    Returns
    -------
    str or None
    """
    if est.wall_s <= WARN_CAMPAIGN_SECONDS:
        return None
    return (f"warning: {est.runs} runs, {est.sim_s:.3g} s simulated, expected to take about {est.wall_s / 3600:.1f} h "
            f"on {est.workers} worker(s) at a conservative real-time factor of "
            f"{REAL_TIME_FACTOR['full']:g}x (full model) / {REAL_TIME_FACTOR['vertical']:g}x (vertical) per core")
