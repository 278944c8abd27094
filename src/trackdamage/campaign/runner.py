"""Run a campaign into a directory: plan, dispatch the pending runs, write the table, then the report.

Layout of a campaign directory ``DIR``::

    DIR/campaign.json     the validated campaign config and the engine version (what was asked)
    DIR/plan.json         the planned runs: run id, design point, role (what has to exist)
    DIR/runs/<id>.json    one record per finished run, done or failed (what exists)
    DIR/runs.csv          one row per planned run (with its ``replicate``)
    DIR/table.csv         one row per design point (+ table.parquet, table.nc for grids): with replicates = 1 the
                          same rows as runs.csv; with replicates > 1 the mean, _sd, _ci95 over the replicates
    DIR/summary.json, DIR/models/, DIR/figures/   the report (indices, surrogates, maps)

    DIR/quarantine/       files that failed verification, kept aside with ``<name>.reason.json`` (see store.py)
    DIR/previous/<time>/  the campaign.json, plan.json, tables and report of an earlier campaign of this folder

Resume is by construction: on every start the plan is rebuilt from the config, every run whose record exists and
verifies (:meth:`RunStore.read`) is skipped, and only the others are dispatched. Records are written atomically and
named by run id, so a campaign killed at any moment (SIGINT, SIGKILL, power loss) loses at most the runs in flight
and never stores a run twice.

A folder belongs to one campaign (:func:`claim_directory`): its identity is :func:`campaign_identity`, a hash of the
validated campaign config (after the CLI overrides ``--speeds``, ``--flat-lengths``, ``--distance``, which change
the runs) without ``replicates`` (more or fewer replicates extend or shrink the same points: the folder resumes).
The executor, workers, scheduler and progress options are not part of the config. Another campaign is refused
unless ``force``; with ``force`` (or when only the engine version changed) the old campaign.json, plan.json, tables
and report are moved to ``DIR/previous/<UTC time>/`` and nothing is deleted (the old runs stay in ``runs/``).
"""

from __future__ import annotations

import errno
import json
import os
import time
from pathlib import Path
from typing import Any, Callable

from ..errors import InputError
from . import executors as ex
from .config import CampaignConfig
from .design import plan_runs
from .execute import CampaignResult, _note, dispatch, execute_plan, finish, task_of  # noqa: F401 (re-exported)
from .plan import (  # noqa: F401 (re-exported: the runner's former public names)
    PLAN_SCHEMA,
    _differences,
    _identity_dict,
    _load_checked,
    campaign_identity,
    check_campaign,
    check_plan,
    read_campaign,
    read_campaign_config,
    read_plan,
    read_verified_folder,
    write_plan,
)
from .store import RunStore, StoreError, describe_os_error, move_to_quarantine, quarantined

_HELD_LOCKS: dict[int, Any] = {}  # fd -> open lock file of every campaign lock this process holds


def _drop_inherited_locks() -> None:
    """In a forked child: let go of the parent's campaign locks.

    ``flock`` locks belong to the open file description, which a forked child shares (close-on-exec does not help
    without an exec), so a pool worker would otherwise keep the folder locked after the campaign process died. The
    child points each inherited descriptor at ``/dev/null`` (``dup2``) instead of closing it, so the number stays
    valid and a later close of the file object cannot hit another file; the parent's lock is unaffected (it is
    released only when every descriptor of the description is gone, flock(2)).
    """
    if not _HELD_LOCKS:
        return
    null = os.open(os.devnull, os.O_RDONLY)
    try:
        for fd in list(_HELD_LOCKS):
            try:
                os.dup2(null, fd, inheritable=False)
            except OSError:
                pass
    finally:
        os.close(null)
    _HELD_LOCKS.clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_drop_inherited_locks)


class _DirLock:
    """An exclusive advisory lock on ``DIR/.lock``, held by the campaign process only.

    The OS lock (``flock``) is the truth: it dies with its holder, even by SIGKILL, so a lock is never stale. Worker
    processes do not hold it: the file is opened close-on-exec (spawned workers never see it) and a forked child lets
    go of it at once (:func:`_drop_inherited_locks`). The file also says who holds it (pid, host, start time), for
    the message a second campaign gets.
    """

    def __init__(self, directory: Path):
        self.path = directory / ".lock"
        self.fh = None

    def __enter__(self):
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.fh = open(self.path, "a+", encoding="utf-8")  # not inheritable (PEP 446): O_CLOEXEC
        try:
            import fcntl
        except ImportError:  # pragma: no cover - Windows: no advisory lock
            return self
        try:
            fcntl.flock(self.fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = self._holder()
            self.fh.close()
            self.fh = None
            raise InputError(
                f"another campaign is running in {self.path.parent}{holder} (lock {self.path}); wait for it to "
                "end or stop it"
            ) from None
        _HELD_LOCKS[self.fh.fileno()] = self.fh
        import socket

        try:
            self.fh.seek(0)
            self.fh.truncate()
            self.fh.write(json.dumps({"pid": os.getpid(), "host": socket.gethostname(),
                                      "started": time.strftime("%Y-%m-%dT%H:%M:%S%z")}) + "\n")
            self.fh.flush()
        except OSError:  # the note is for the message only; the OS lock is what counts
            pass
        return self

    def _holder(self) -> str:
        try:
            self.fh.seek(0)
            info = json.loads(self.fh.read() or "{}")
            return f" (pid {int(info['pid'])} on {info['host']}, since {info['started']})"
        except (OSError, ValueError, KeyError, TypeError):
            return ""

    def __exit__(self, *exc):
        if self.fh is not None:
            _HELD_LOCKS.pop(self.fh.fileno(), None)
            try:
                self.fh.seek(0)
                self.fh.truncate()
            except OSError:
                pass
            self.fh.close()
            self.fh = None


def resolve_workers(workers: int | None) -> int:
    """The number of worker processes: ``workers``, or every core for None or 0.

    Parameters
    ----------
    workers : int or None
        Requested workers.

    Returns
    -------
    int
    """
    if workers is None or workers == 0:
        return os.cpu_count() or 1
    if workers < 0:
        raise InputError(f"--workers must be >= 1, got {workers}")
    return workers


#: the files of a campaign's outputs that another campaign in the same folder would replace
OWNED_FILES = ("campaign.json", "plan.json", "runs.csv", "table.csv", "table.parquet", "table.nc", "summary.json",
               "adaptive.json", "models", "figures")


def archive_outputs(directory: Path) -> Path | None:
    """Move the folder's campaign files (:data:`OWNED_FILES`) to ``DIR/previous/<UTC time>[-n]/``; nothing is deleted.
    Returns the archive folder, or None if there was nothing to move.

    Parameters
    ----------
    directory : pathlib.Path
        The campaign folder.

    Returns
    -------
    pathlib.Path or None
    """
    present = [n for n in OWNED_FILES if (directory / n).exists()]
    if not present:
        return None
    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    dest = directory / "previous" / stamp
    n = 0
    while dest.exists():
        n += 1
        dest = directory / "previous" / f"{stamp}-{n}"
    dest.mkdir(parents=True)
    for name in present:
        os.replace(directory / name, dest / name)
    return dest


def claim_directory(directory: Path, cfg: CampaignConfig, engine_version: str, *, force: bool = False,
                    source: str | None = None) -> dict[str, Any]:
    """Check that ``directory`` is empty or belongs to the campaign ``cfg`` (:func:`campaign_identity`); call with
    the folder's lock held.

    * a campaign.json or plan.json that fails verification is moved to ``quarantine/`` (it is rebuilt from ``cfg``);
    * a folder of another campaign raises :class:`InputError` naming both, unless ``force``: then the old campaign
      files are moved to ``previous/<time>/`` (:func:`archive_outputs`); the runs stay in ``runs/``;
    * the same campaign with another engine version: the old files are moved to ``previous/`` as well (its runs
      are keyed apart, its table would be replaced).

    Returns what was done: ``{"quarantined": [...], "archived": path or None}``.

    Parameters
    ----------
    directory, cfg, engine_version
        Shared campaign parameters, described once in :mod:`trackdamage.campaign`.
    force : bool, optional
        Take over a folder of another campaign (its files archived).
    source : str, optional
        Where the configuration came from, for the messages.

    Returns
    -------
    dict
    """
    info: dict[str, Any] = {"quarantined": [], "archived": None}
    old_hash = old_ev = None

    def verified(name: str, check: Callable) -> tuple[Any, Any]:
        """(content, checked value) of DIR/name, or (None, None) if it is absent or bad (then it is quarantined)."""
        path = directory / name
        if not path.exists():
            return None, None
        data, checked, why = _load_checked(path, check)
        if why is None:
            return data, checked
        move_to_quarantine(path, directory, f"{name}: {why}")
        info["quarantined"].append(f"{name}: {why}")
        return None, None

    data, old_cfg = verified("campaign.json", check_campaign)
    if old_cfg is not None:
        old_hash, old_ev = campaign_identity(old_cfg), data["engine_version"]
    data, _ = verified("plan.json", check_plan)
    if data is not None and old_hash is None and isinstance(data.get("campaign_hash"), str):
        old_hash, old_ev = data["campaign_hash"], data["engine_version"]  # campaign.json was bad: the plan's
    for q in info["quarantined"]:
        _note(f"{directory}/{q}; moved to {directory}/quarantine/ and rebuilt from the campaign config")
    new_hash = campaign_identity(cfg)
    if old_hash is not None and old_hash != new_hash:
        what = f"the campaign of {source}" if source else "the campaign"
        if old_cfg is not None:
            diff = _differences(_identity_dict(old_cfg), _identity_dict(cfg))
            old_desc = f"campaign {old_cfg.name!r} (hash {old_hash})"
            diff_txt = f"; they differ in {', '.join(diff[:6])}{', ...' if len(diff) > 6 else ''}"
        else:
            old_desc, diff_txt = f"a campaign with hash {old_hash} (from plan.json)", ""
        if not force:
            raise InputError(
                f"{directory} belongs to {old_desc}, not to {what} ({cfg.name!r}, hash {new_hash}, with the command "
                f"line's overrides){diff_txt}: "
                f"use another --out, or --force to run it here (the old campaign's files are then kept in "
                f"{directory}/previous/ and no run is deleted)"
            )
        info["archived"] = archive_outputs(directory)
        if info["archived"] is not None:
            _note(f"--force: {directory} held {old_desc}; its files are kept in {info['archived']}")
    elif old_ev is not None and old_ev != engine_version:
        info["archived"] = archive_outputs(directory)
        if info["archived"] is not None:
            _note(f"{directory} was run with engine {old_ev!r}, now {engine_version!r}: the old tables and report are "
                  f"kept in {info['archived']} (its runs stay in runs/, keyed by engine version)")
    return info


def run_campaign(
    cfg: CampaignConfig,
    out_dir: str | Path,
    *,
    executor: str = "process",
    workers: int | None = None,
    scheduler: str | None = None,
    run_fn: Callable | None = None,
    engine_version: str | None = None,
    retry_failed: bool = False,
    report: bool = True,
    progress: bool | None = None,
    client: Any = None,
    force: bool = False,
    source: str | None = None,
) -> CampaignResult:
    """Run (or resume) the campaign ``cfg`` in ``out_dir``; return the table and counts.

    ``out_dir`` must be new, or hold this campaign (:func:`claim_directory`); ``force`` runs another campaign there,
    keeping the old one's files under ``previous/``. ``source`` (e.g. the TOML's path) names ``cfg`` in messages.
    A file that cannot be written (disk full) raises :class:`~trackdamage.campaign.store.StoreError`.

    ``run_fn(config_dict) -> summary dict`` replaces the engine (tests, oracles); give ``engine_version`` with it so
    its records are keyed apart from the engine's. ``executor`` is ``serial``, ``process`` (default; ``workers``
    processes, all cores if None) or ``dask`` (a ``scheduler`` address, a ``client``, or a LocalCluster).

    Parameters
    ----------
    cfg, executor, scheduler, run_fn, retry_failed, progress, client
        Shared campaign parameters, described once in :mod:`trackdamage.campaign`; all but ``cfg`` optional.
    out_dir : str or pathlib.Path
        The campaign folder.
    workers : int, optional
        Number of worker processes; default every core.
    engine_version : str, optional
        Engine version; default the package's.
    report : bool, optional
        Write the report.
    force, source : bool, str, optional
        As in :func:`claim_directory`.

    Returns
    -------
    CampaignResult
    """
    t0 = time.perf_counter()
    directory = Path(out_dir)
    if executor == "dask" and scheduler is None and client is None and workers is None:
        workers = os.cpu_count() or 1
    if scheduler is not None and executor != "dask":
        executor = "dask"
    nworkers = resolve_workers(workers)
    if engine_version is None:
        engine_version = ex.engine_version() if run_fn is None else "custom"
    store = RunStore(directory, quarantine=True)
    try:
        return _run_locked(cfg, directory, store, executor=executor, workers=nworkers, scheduler=scheduler,
                           run_fn=run_fn, engine_version=engine_version, retry_failed=retry_failed, report=report,
                           progress=progress, client=client, t0=t0, force=force, source=source)
    except OSError as exc:
        if not isinstance(exc, StoreError) and exc.errno not in _WRITE_ERRNOS:
            raise
        what = str(exc) if isinstance(exc, StoreError) else (
            f"cannot write in {directory}" + (f" ({exc.filename})" if getattr(exc, "filename", None) else "")
            + f": {describe_os_error(exc)}")
        raise StoreError(f"{what}; every record written before in {store.runs_dir} is intact: free some space (or fix "
                         "the folder) and run the same command again to resume", exc.errno) from None


#: errors of a write that say the folder cannot take it (full, quota, read-only, no permission)
_WRITE_ERRNOS = {errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM, errno.EIO}


def _run_locked(cfg, directory, store, *, executor, workers, scheduler, run_fn, engine_version, retry_failed,
                report, progress, client, t0, force, source) -> CampaignResult:
    nworkers = workers
    with _DirLock(directory):
        store.create()
        store.clean_temporaries()
        claim_directory(directory, cfg, engine_version, force=force, source=source)
        if cfg.design.kind == "adaptive":
            from .adaptive import run_adaptive

            return run_adaptive(
                cfg, directory, store, executor=executor, workers=nworkers, scheduler=scheduler, run_fn=run_fn,
                engine_version=engine_version, retry_failed=retry_failed, report=report, progress=progress,
                client=client, t0=t0,
            )
        plan = plan_runs(cfg, engine_version)
        write_plan(directory, cfg, plan, engine_version)
        n_computed = execute_plan(
            plan, store, engine_version, executor=executor, workers=nworkers, scheduler=scheduler, run_fn=run_fn,
            retry_failed=retry_failed, progress=progress, client=client, directory=directory, cfg=cfg,
        )
        return finish(cfg, directory, store, plan, engine_version, n_computed, t0, report=report)


def campaign_status(directory: str | Path) -> dict[str, Any]:
    """What is done, failed and pending in a campaign directory (from plan.json and the run store), which records
    fail verification (``invalid``: counted as pending, quarantined by the next run) and what is in quarantine.

    Parameters
    ----------
    directory : str or pathlib.Path
        The campaign folder.

    Returns
    -------
    dict
    """
    meta, plan = read_plan(directory)
    store = RunStore(directory)
    replicates = int(meta.get("replicates", 1))
    done, failed, pending = [], [], []
    for r in plan:
        rec = store.read(r.run_id)
        if rec is None:
            pending.append(r)
        elif rec.get("status") == "done":
            done.append(r)
        else:
            failed.append((r, rec.get("error") or ""))
    done_ids = {r.run_id for r in done}
    q = quarantined(directory)
    return {
        "directory": str(directory),
        "engine_version": meta.get("engine_version"),
        "replicates": replicates,
        "points": len({r.point_id for r in plan}),
        "points_done": len({r.point_id for r in plan} - {r.point_id for r in plan if r.run_id not in done_ids}),
        "planned": len(plan),
        "done": len(done),
        "failed": len(failed),
        "pending": len(pending),
        "failed_runs": [{"run_id": r.run_id, "point": r.point, "replicate": r.replicate, "error": e}
                        for r, e in failed],
        "pending_runs": [{"run_id": r.run_id, "point": r.point, "replicate": r.replicate} for r in pending],
        "invalid": len(store.invalid),
        "invalid_runs": [{"run_id": k, "file": f"runs/{k}.json", "reason": v} for k, v in store.invalid.items()],
        "quarantined": len(q),
        "quarantined_files": q,
    }
