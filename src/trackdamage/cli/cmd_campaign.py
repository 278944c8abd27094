"""``trackdamage campaign run | status | report``: the technique route of Fig. 8 in one command, resumable."""

from __future__ import annotations

import contextlib
import json
import os
from pathlib import Path
from typing import Optional

import typer

from ..errors import InputError
from . import app

campaign_app = typer.Typer(
    help="Run a whole campaign (design, simulations, indices, surrogates, maps); resume it; report on it.",
    no_args_is_help=True,
)
app.add_typer(campaign_app, name="campaign")


def _floats(option: str, text: Optional[str]) -> Optional[list[float]]:
    if text is None:
        return None
    out = []
    for part in text.split(","):
        part = part.strip()
        if not part:
            continue
        try:
            out.append(float(part))
        except ValueError:
            raise InputError(f"{option}: {part!r} is not a number (give a comma-separated list, e.g. 30,60,90)") from None
    if not out:
        raise InputError(f"{option}: no values in {text!r}")
    return out


@campaign_app.command("run")
def run(
    config: Path = typer.Argument(..., help="campaign TOML file (see examples/paper-grid.toml)"),
    out: Path = typer.Option(..., "--out", "-o", help="campaign directory (created; reused to resume)"),
    executor: str = typer.Option("process", help="serial | process | dask"),
    workers: Optional[int] = typer.Option(None, help="worker processes (default: all cores)"),
    scheduler: Optional[str] = typer.Option(None, help="address of a Dask scheduler, e.g. tcp://10.0.0.5:8786"),
    speeds: Optional[str] = typer.Option(None, help="override the speeds, km/h, e.g. 30,60,90"),
    flat_lengths: Optional[str] = typer.Option(None, "--flat-lengths", help="override the flat lengths, mm, e.g. 0,20,40"),
    distance: Optional[float] = typer.Option(None, help="override the simulated distance per run, m"),
    replicates: Optional[int] = typer.Option(
        None, help="runs per design point with seeds base.seed + 0..N-1 (overrides the TOML's replicates)"
    ),
    simulator: str = typer.Option(
        "engine", help="engine (our simulation) | paper-table (look up the paper's Table B1: a benchmark oracle)"
    ),
    retry_failed: bool = typer.Option(False, "--retry-failed", help="compute failed runs again"),
    force: bool = typer.Option(
        False, "--force",
        help="run in a folder of another campaign: its campaign.json, plan.json, tables and report are moved to "
             "DIR/previous/<time>/, its runs stay; nothing is deleted",
    ),
    no_report: bool = typer.Option(False, "--no-report", help="stop after the table (no surrogates, no maps)"),
    progress: Optional[bool] = typer.Option(None, "--progress/--no-progress", help="progress bar (default: if stderr is a terminal)"),
    max_steps: Optional[float] = typer.Option(None, "--max-steps", help="refuse runs of more steps than this "
                                              "(default 2e8, or $TRACKDAMAGE_MAX_STEPS)"),
    max_runs: Optional[float] = typer.Option(None, "--max-runs", help="refuse campaigns of more runs than this "
                                             "(default 1e5, or $TRACKDAMAGE_MAX_RUNS)"),
) -> None:
    """Run or resume a campaign; writes DIR/table.csv, DIR/summary.json, DIR/figures/.

    Exit code 0 when every run finished, 1 when some runs failed (they are recorded with their error, the others and
    the report are written), 2 for bad input, a folder of another campaign (without --force) or a file that cannot
    be written (disk full).
    """
    from ..campaign import CampaignConfig, run_campaign

    if executor not in ("serial", "process", "dask"):
        raise InputError(f"--executor: unknown executor {executor!r}: use serial, process or dask")
    if workers is not None and workers < 1:
        raise InputError(f"--workers must be >= 1, got {workers}")
    if replicates is not None and replicates < 1:
        raise InputError(f"--replicates must be >= 1, got {replicates}")
    cfg = CampaignConfig.from_toml(config)
    if replicates is not None:
        cfg = cfg.with_overrides(replicates=replicates)
    if speeds is not None or flat_lengths is not None or distance is not None:
        cfg = cfg.with_overrides(
            speeds=_floats("--speeds", speeds), flat_lengths=_floats("--flat-lengths", flat_lengths), distance_m=distance
        )
    run_fn = engine_version = None
    if simulator == "paper-table":
        from ..campaign.oracle import ORACLE_VERSION, paper_table_run

        run_fn, engine_version = paper_table_run, ORACLE_VERSION
    elif simulator != "engine":
        raise InputError(f"--simulator: unknown simulator {simulator!r}: use engine or paper-table")
    with _limits(max_steps, max_runs):
        _preflight(cfg, executor, workers, simulator == "engine")
        try:
            res = run_campaign(
                cfg, out, executor=executor, workers=workers, scheduler=scheduler, retry_failed=retry_failed,
                report=not no_report, progress=progress, run_fn=run_fn, engine_version=engine_version, force=force,
                source=str(config),
            )
        except KeyboardInterrupt:
            typer.echo(f"interrupted: the finished runs are stored in {out}; run the same command again to resume",
                       err=True)
            raise
    typer.echo(
        f"{res.directory}: {res.n_done} done, {res.n_failed} failed, {res.n_pending} pending of {res.n_planned} "
        f"({res.n_computed} computed now, {res.wall_s:.1f} s)"
        + (f"; {len(res.table)} points x {cfg.replicates} replicates (seeds base.seed + 0..{cfg.replicates - 1})"
           if cfg.replicates > 1 else "")
    )
    if res.report:
        mode = res.report.get("headline", {}).get("mode")
        ranges = res.report.get("campaign", {}).get("ranges", {})
        reasons = res.report.get("campaign", {}).get("index_reasons", {})
        for q, by_mode in res.report.get("indices", {}).items():
            e = by_mode.get(mode) or next(iter(by_mode.values()), {})
            lo, hi = ranges.get(q, (float("nan"), float("nan")))
            if q not in ranges and q in reasons:
                typer.echo(f"  {q}: NaN, cannot be computed: {reasons[q]}")
            elif "loo" in e and "rmse" in e["loo"]:
                typer.echo(f"  {q}: {lo:.4g} .. {hi:.4g}; Kriging ({mode}) LOO RMSE {e['loo']['rmse']:.3g}")
            else:
                typer.echo(f"  {q}: {lo:.4g} .. {hi:.4g}; no surrogate ({e.get('error', 'not fitted')})")
        typer.echo(f"  summary: {res.directory / 'summary.json'}, maps: {res.directory / 'figures'}")
    if res.n_failed:
        # everything finished is written; a non-zero exit tells a script that some runs need attention
        typer.echo(f"{res.n_failed} run(s) failed; see `trackdamage campaign status {res.directory}`", err=True)
        raise typer.Exit(1)


@contextlib.contextmanager
def _limits(max_steps: Optional[float], max_runs: Optional[float]):
    """``--max-steps`` / ``--max-runs`` as the environment variables that every run's preflight reads (inherited by
    local worker processes; a remote Dask worker needs them in its own environment), restored afterwards."""
    from .. import preflight as pf

    new = {}
    if max_steps is not None:
        new[pf.ENV_MAX_STEPS] = repr(pf.max_steps(max_steps))
    if max_runs is not None:
        new[pf.ENV_MAX_RUNS] = repr(pf.max_runs(max_runs))
    old = {k: os.environ.get(k) for k in new}
    os.environ.update(new)
    try:
        yield
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _preflight(cfg, executor: str, workers: Optional[int], simulated: bool) -> None:
    """Count the runs and check every point's steps before the design is built; warn (one stderr line) when the
    campaign will take more than an hour at the conservative real-time factor (:mod:`trackdamage.preflight`)."""
    from ..campaign.estimate import campaign_warning, check_campaign

    est = check_campaign(cfg, workers=1 if executor == "serial" else workers, simulate=simulated)
    warning = campaign_warning(est)
    if warning:
        typer.echo(warning, err=True)


@campaign_app.command("status")
def status(
    directory: Path = typer.Argument(..., help="campaign directory"),
    as_json: bool = typer.Option(False, "--json", help="machine-readable output"),
) -> None:
    """Say what is done, failed and pending in a campaign directory."""
    from ..campaign import campaign_status

    st = campaign_status(directory)
    if as_json:
        typer.echo(json.dumps(st, indent=1))
        return
    typer.echo(f"{st['directory']}: {st['planned']} planned, {st['done']} done, {st['failed']} failed, {st['pending']} pending")
    if st["replicates"] > 1:
        typer.echo(f"  {st['replicates']} replicates per point: {st['points_done']} of {st['points']} points complete")
    for f in st["failed_runs"]:
        typer.echo(f"  failed {f['run_id']} {_point(f['point'])}{_rep(f, st)}: {f['error']}")
    if st["pending"] and st["pending"] <= 20:
        for p in st["pending_runs"]:
            typer.echo(f"  pending {p['run_id']} {_point(p['point'])}{_rep(p, st)}")
    if st["invalid"]:
        typer.echo(f"  {st['invalid']} invalid run record(s), counted as pending (the next `campaign run` moves them "
                   "to quarantine/ and computes them again):")
        for f in st["invalid_runs"]:
            typer.echo(f"    {f['file']}: {f['reason']}")
    if st["quarantined"]:
        typer.echo(f"  {st['quarantined']} file(s) in quarantine ({Path(st['directory']) / 'quarantine'}):")
        for f in st["quarantined_files"]:
            typer.echo(f"    {f['quarantined']} (was {f['file']}): {f['reason']}")


def _rep(run: dict, st: dict) -> str:
    return f" (replicate {run['replicate']})" if st["replicates"] > 1 else ""


def _point(p: dict) -> str:
    return ", ".join(f"{k}={v}" for k, v in p.items())


@campaign_app.command("report")
def report(directory: Path = typer.Argument(..., help="campaign directory")) -> None:
    """Rebuild the table, indices, surrogates, maps and summary.json of a campaign from its run store."""
    from ..campaign import report_from_directory

    rep = report_from_directory(directory)
    camp = rep["campaign"]
    reps = camp.get("replicates", 1)
    typer.echo(f"{directory}/summary.json: {camp['runs']['done']} runs done"
               + (f" ({camp['points']} points x {reps} replicates; table.csv: means and _ci95, runs.csv: runs; "
                  + (f"; surrogates ({rep['headline'].get('mode')}) fitted with the replicate noise" if rep["surrogate"].get("noise")
                     else "") + ")" if reps > 1 else ""))
    for q, why in camp.get("index_reasons", {}).items():
        typer.echo(f"  {q}: NaN where it cannot be computed: {why}")
    for path in rep.get("files", []):
        typer.echo(f"  {Path(directory) / path}")
