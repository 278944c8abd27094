"""Execute a planned campaign: dispatch the runs not yet stored, then write the tables and the report.

Shared by the full-design runner (:mod:`trackdamage.campaign.runner`) and the adaptive design
(:mod:`trackdamage.campaign.adaptive`), below both of them so that neither imports the other's caller (issue 11).
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import pandas as pd

from ..errors import InputError
from . import executors as ex
from .config import CampaignConfig
from .design import PlannedRun
from .progress import Progress
from .store import RunStore
from .table import campaign_tables, write_runs, write_table


@dataclass
class CampaignResult:
    directory: Path
    table: pd.DataFrame
    n_planned: int
    n_done: int
    n_failed: int
    n_pending: int
    n_computed: int  # runs computed by this call
    wall_s: float
    report: dict[str, Any] | None = None
    extra: dict[str, Any] = field(default_factory=dict)


def task_of(run: PlannedRun, engine_version: str) -> dict[str, Any]:
    """The task dict a worker runs for ``run``.

    Parameters
    ----------
    run : PlannedRun
        The planned run.
    engine_version : str
        Version string of the engine (part of every run id).

    Returns
    -------
    dict
    """
    return {
        "run_id": run.run_id,
        "engine_version": engine_version,
        "config": run.config.model_dump(),
        "point": run.point,
        "role": run.role,
    }


def _note(message: str) -> None:
    print(f"note: {message}", file=sys.stderr, flush=True)


def dispatch(
    tasks: list[dict[str, Any]],
    store: RunStore,
    *,
    executor: str,
    workers: int,
    scheduler: str | None,
    run_fn: Callable | None,
    progress: Progress,
    client: Any = None,
) -> int:
    """Run ``tasks`` on the chosen executor; the parent writes any record a worker could not. Returns how many ran.

    Parameters
    ----------
    tasks : list of dict
        The tasks (:func:`task_of`).
    store, executor, workers, scheduler, run_fn, client
        Shared campaign parameters, described once in :mod:`trackdamage.campaign`.
    progress : Progress
        The progress line.

    Returns
    -------
    int
    """
    if executor not in ex.EXECUTORS:
        raise InputError(f"unknown executor {executor!r}: use {', '.join(ex.EXECUTORS)}")
    store_dir = str(store.root)
    if not tasks:
        return 0
    if executor == "serial":
        it = ex.run_serial(tasks, store_dir, run_fn)
    elif executor == "process":
        it = ex.run_process_pool(tasks, store_dir, run_fn, min(workers, len(tasks)))
    else:
        it = ex.run_dask(tasks, store_dir, run_fn, scheduler=scheduler, workers=workers, client=client)
    n = 0
    try:
        for rec in it:
            written = rec.pop("_written", False)
            if not written or not store.has(rec["run_id"]):
                store.write(rec)
            n += 1
            progress.update(rec["status"])
    finally:
        close = getattr(it, "close", None)
        if close is not None:
            close()  # end the executor's generator now (it cancels what is queued), not at garbage collection
    return n


def execute_plan(
    plan: list[PlannedRun],
    store: RunStore,
    engine_version: str,
    *,
    executor: str,
    workers: int,
    scheduler: str | None,
    run_fn: Callable | None,
    retry_failed: bool,
    progress: bool | None,
    client: Any,
    directory: Path,
    cfg: CampaignConfig,
) -> int:
    """Dispatch the runs of ``plan`` not yet in the store; on an interrupt, write the table of what exists, re-raise.

    Parameters
    ----------
    plan, store, engine_version, executor, workers, scheduler, run_fn, retry_failed, progress, client, directory, cfg
        Shared campaign parameters, described once in :mod:`trackdamage.campaign`.

    Returns
    -------
    int
    """
    stored = {}
    for r in plan:  # a record that fails verification counts as absent (and goes to quarantine): it runs again
        rec = store.read(r.run_id) if store.has(r.run_id) else None
        if rec is not None:
            stored[r.run_id] = rec["status"]
    if store.moved:
        _note(f"{len(store.moved)} run record(s) in {store.runs_dir} failed verification and run again; moved to "
              f"{store.root / 'quarantine'} (see `trackdamage campaign status {store.root}`)")
        store.moved.clear()
    if retry_failed:
        stored = {k: v for k, v in stored.items() if v != "failed"}
    todo = [r for r in plan if r.run_id not in stored]
    bar = Progress(
        len(plan),
        already_done=sum(1 for v in stored.values() if v == "done"),
        already_failed=sum(1 for v in stored.values() if v == "failed"),
        force=bool(progress),
    )
    if progress is False:
        bar.enabled = False
    bar.draw()
    try:
        return dispatch(
            [task_of(r, engine_version) for r in todo], store, executor=executor, workers=workers,
            scheduler=scheduler, run_fn=run_fn, progress=bar, client=client,
        )
    except KeyboardInterrupt:
        bar.close()
        runs, table = campaign_tables(plan, store, cfg)
        write_runs(runs, directory)
        write_table(table, directory, axes=cfg.axes, grid=cfg.design.kind == "grid")
        raise
    finally:
        bar.close()


def finish(
    cfg: CampaignConfig,
    directory: Path,
    store: RunStore,
    plan: list[PlannedRun],
    engine_version: str,
    n_computed: int,
    t0: float,
    *,
    report: bool,
    extra: dict[str, Any] | None = None,
) -> CampaignResult:
    """Write the table (with indices) and, if asked, the report; return the result.

    Parameters
    ----------
    cfg, directory, store, plan, engine_version
        Shared campaign parameters, described once in :mod:`trackdamage.campaign`.
    n_computed : int
        Runs computed in this session.
    t0 : float
        Start time (``time.time()``) [s].
    report : bool
        Write the report.
    extra : dict, optional
        Extra entries of the summary.

    Returns
    -------
    CampaignResult
    """
    from .report import make_report, table_with_indices

    runs, table = campaign_tables(plan, store, cfg)
    table = table_with_indices(table, cfg, engine_version)
    write_runs(runs, directory)
    write_table(table, directory, axes=cfg.axes, grid=cfg.design.kind == "grid")
    rep = None
    if report and cfg.surrogate.enabled:
        rep = make_report(cfg, directory, table, engine_version, extra=extra, runs=runs)
    counts = runs["status"].value_counts()
    return CampaignResult(
        directory=directory,
        table=table,
        n_planned=len(plan),
        n_done=int(counts.get("done", 0)),
        n_failed=int(counts.get("failed", 0)),
        n_pending=int(counts.get("pending", 0)),
        n_computed=n_computed,
        wall_s=time.perf_counter() - t0,
        report=rep,
        extra=dict(extra or {}),
    )
