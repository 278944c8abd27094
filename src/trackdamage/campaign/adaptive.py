"""Adaptive design: add runs where the surrogates are least sure, until a target accuracy or a budget of runs.

Beyond the paper (which uses a fixed grid, Section 4, and names the uniform design as its sampling principle, Section
3.3 Step 1). The loop is the classic sequential design of computer experiments (Sacks, Welch, Mitchell & Wynn 1989,
Statist. Sci. 4(4), Section 6; Jones, Schonlau & Welch 1998): fit the Kriging surrogate of every index, then add the
candidate points with the largest

* ``criterion = "mse"``: Kriging RMSE (Eq. 13 of Ye et al.), each index's RMSE divided by the range of that index
  over the runs so far, maximum over the indices; or
* ``criterion = "loo"``: the same, weighted by ``1 + |e_LOO| / mean |e_LOO|`` of the nearest run (the
  leave-one-out cross-validation error tells where the surrogate is wrong, the MSE where it is unsure; cf. Liu, Xu,
  Wang, Struct. Multidiscip. Optim. 2017 "a sequential Kriging modeling approach based on LOO cross-validation").

Candidates are the full grid of the [vary] levels (give ``step`` or ``levels`` for its resolution); a batch of several
points is spread by excluding candidates closer than half the grid spacing (in the unit cube) to a point already
chosen in the same batch. The loop stops when every index's LOO RMSE divided by its range is below
``design.target_nrmse`` or the budget is spent. Everything is deterministic, so a resumed adaptive campaign takes the
same steps and finds its runs in the store.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable

import numpy as np

from .config import CampaignConfig
from .design import design_points
from .store import RunStore, write_json_atomic


def unit_coords(cfg: CampaignConfig, points: list[dict[str, Any]], inputs: tuple[str, ...]) -> np.ndarray:
    """Points mapped to the unit cube of the inputs' ranges.

    Parameters
    ----------
    cfg : CampaignConfig
        The validated campaign configuration.
    points : list of dict
        Design points, input name -> value in the input's unit.
    inputs : tuple of str
        The varied inputs.

    Returns
    -------
    numpy.ndarray
        (n, d) coordinates in [0, 1]^d.
    """
    X = np.array([[float(p[a]) for a in inputs] for p in points], dtype=float).reshape(len(points), len(inputs))
    lo = np.array([cfg.vary[a].bounds[0] for a in inputs])
    hi = np.array([cfg.vary[a].bounds[1] for a in inputs])
    span = np.where(hi > lo, hi - lo, 1.0)
    return (X - lo) / span


def snap_to_candidates(U: np.ndarray, C: np.ndarray) -> list[int]:
    """Indices of the nearest distinct candidate (unit coords) to each point of ``U``, in order.

    Parameters
    ----------
    U : numpy.ndarray
        (k, d) points in unit coordinates.
    C : numpy.ndarray
        (m, d) candidates in unit coordinates.

    Returns
    -------
    list of int
    """
    taken: list[int] = []
    for u in U:
        d = np.sum((C - u) ** 2, axis=1)
        for j in np.argsort(d, kind="stable"):
            if int(j) not in taken:
                taken.append(int(j))
                break
    return taken


def loo_nrmse(model: Any, y: np.ndarray) -> float:
    """LOO RMSE of a fitted surrogate divided by the range of its training responses (inf if not available).

    Parameters
    ----------
    model : Kriging
        A fitted surrogate.
    y : numpy.ndarray
        Its training responses (the index's unit).

    Returns
    -------
    float
        Normalised leave-one-out RMSE [1].
    """
    rng = float(np.nanmax(y) - np.nanmin(y)) if len(y) else 0.0
    try:
        rmse = float(model.loo()["rmse"])
    except Exception:
        return float("inf")
    if rng <= 0.0:
        return 0.0 if rmse == 0.0 else float("inf")
    return rmse / rng


def _loo_residuals(model: Any) -> np.ndarray | None:
    try:
        return np.abs(np.asarray(model.loo_residuals(), dtype=float))
    except Exception:
        return None


def propose(
    models: dict[str, Any],
    ys: dict[str, np.ndarray],
    X_done: np.ndarray,
    U_done: np.ndarray,
    C: np.ndarray,
    U_cand: np.ndarray,
    available: np.ndarray,
    batch: int,
    criterion: str = "mse",
) -> list[int]:
    """Pick up to ``batch`` candidate indices (among ``available``) with the largest normalised uncertainty score.

    ``C`` are the candidates in input units (what the models take), ``U_cand`` the same in unit coords.

    Parameters
    ----------
    models : dict of str to Kriging
        Fitted surrogate per index.
    ys : dict of str to numpy.ndarray
        Training responses per index.
    X_done : numpy.ndarray
        Inputs of the runs done, in input units.
    U_done : numpy.ndarray
        The same in unit coordinates.
    C : numpy.ndarray
        Candidates in input units.
    U_cand : numpy.ndarray
        Candidates in unit coordinates.
    available : numpy.ndarray
        Indices of the candidates still free.
    batch : int
        Number of points to propose.
    criterion : str, optional
        Uncertainty score, e.g. ``"mse"``.

    Returns
    -------
    list of int
    """
    score = np.zeros(len(C))
    for q, model in models.items():
        if isinstance(model, str):
            continue
        y = ys[q]
        rng = float(np.nanmax(y) - np.nanmin(y))
        if rng <= 0.0:
            continue
        _, std = model.predict(C, return_std=True)
        s = np.asarray(std, float).ravel() / rng
        if criterion == "loo":
            e = _loo_residuals(model)
            if e is not None and len(e) == len(U_done) and np.mean(e) > 0:
                d = ((U_cand[:, None, :] - U_done[None, :, :]) ** 2).sum(axis=2)
                nearest = np.argmin(d, axis=1)
                s = s * (1.0 + e[nearest] / np.mean(e))
        score = np.maximum(score, s)
    score = np.where(available, score, -np.inf)
    # half the smallest grid spacing of the candidates, in unit coords
    spacing = []
    for k in range(U_cand.shape[1]):
        lv = np.unique(np.round(U_cand[:, k], 9))
        if len(lv) > 1:
            spacing.append(np.min(np.diff(lv)))
    radius = 0.5 * (min(spacing) if spacing else 1.0) * 2.0  # exclude the immediate neighbours within one step
    chosen: list[int] = []
    order = np.argsort(-score, kind="stable")
    for j in order:
        if not np.isfinite(score[j]) or len(chosen) >= batch:
            break
        if any(np.sqrt(np.sum((U_cand[j] - U_cand[c]) ** 2)) < radius for c in chosen):
            continue
        chosen.append(int(j))
    if len(chosen) < batch:  # not enough spread-out points: fill with the next best ones
        for j in order:
            if len(chosen) >= batch or not np.isfinite(score[j]):
                break
            if int(j) not in chosen:
                chosen.append(int(j))
    return chosen


def run_adaptive(
    cfg: CampaignConfig,
    directory: Path,
    store: RunStore,
    *,
    executor: str,
    workers: int,
    scheduler: str | None,
    run_fn: Callable | None,
    engine_version: str,
    retry_failed: bool,
    report: bool,
    progress: bool | None,
    client: Any,
    t0: float,
):
    """The adaptive loop inside :func:`trackdamage.campaign.runner.run_campaign` (design kind ``adaptive``).

    Parameters
    ----------
    cfg, directory, store, executor, workers, scheduler, run_fn, engine_version, retry_failed, progress, client
        Shared campaign parameters, described once in :mod:`trackdamage.campaign`.
    report : bool
        Write the report at the end.
    t0 : float
        Start time of the campaign (``time.time()``) [s].

    Returns
    -------
    CampaignResult
    """
    from .design import plan_runs
    from .report import ConstantResponse, fit_surrogates, head_mode, index_reasons, noisy_mode, table_with_indices
    from .execute import execute_plan, finish
    from .plan import write_plan
    from .table import campaign_tables

    inputs = cfg.surrogate_inputs()
    indices = cfg.surrogate.indices
    mode = head_mode(cfg)
    cand_pts = design_points(cfg, kind="grid")
    U_cand = unit_coords(cfg, cand_pts, inputs)
    C = np.array([[float(p[a]) for a in inputs] for p in cand_pts], dtype=float)
    n0 = cfg.design.n or max(5, 2 * len(inputs) + 1)
    budget = min(cfg.design.budget or len(cand_pts), len(cand_pts))
    batch = cfg.design.batch or workers
    if cfg.design.initial == "grid-corners":
        init = design_points(cfg, kind="grid-corners")
    else:
        init = design_points(cfg, kind=cfg.design.initial, n=min(n0, budget))
    chosen = snap_to_candidates(unit_coords(cfg, init, inputs), U_cand)[:budget]
    history: list[dict[str, Any]] = []
    n_computed = 0
    stop_reason = "budget"
    while True:
        points = [cand_pts[j] for j in chosen]
        plan = plan_runs(cfg, engine_version, points=points)
        write_plan(directory, cfg, plan, engine_version)
        n_computed += execute_plan(
            plan, store, engine_version, executor=executor, workers=workers, scheduler=scheduler, run_fn=run_fn,
            retry_failed=retry_failed, progress=progress, client=client, directory=directory, cfg=cfg,
        )
        table = table_with_indices(campaign_tables(plan, store, cfg)[1], cfg, engine_version)
        design_rows = table[(table["role"] == "design")]
        models = fit_surrogates(design_rows, inputs, indices, cfg.surrogate.options, mode=mode,
                                noise=noisy_mode(cfg), reasons=index_reasons(table))
        done = design_rows[design_rows["status"] == "done"]
        ys = {q: done[q].to_numpy(float) for q in indices if q in done}
        nrmse = {q: (loo_nrmse(m, ys[q]) if not isinstance(m, str) else (0.0 if isinstance(m, ConstantResponse)
                                                                              else float("inf")))
                 for q, m in models.items()}
        history.append({"runs": len(chosen), "loo_nrmse": nrmse})
        if all(v <= cfg.design.target_nrmse for v in nrmse.values()):
            stop_reason = "target"
            break
        if len(chosen) >= budget:
            stop_reason = "budget"
            break
        available = np.ones(len(cand_pts), dtype=bool)
        available[chosen] = False
        # a failed run's point stays chosen (it is not retried) but gives no data
        done_ids = set(done["run_id"])
        first_replicates = [p for p in plan if p.replicate == 0]  # one per chosen point, in order (baseline last)
        done_idx = [j for j, p in zip(chosen, first_replicates) if p.run_id in done_ids]
        X_done = C[done_idx]
        new = propose(
            models, ys, X_done, U_cand[done_idx], C, U_cand, available,
            min(batch, budget - len(chosen)), cfg.design.criterion,
        )
        if not new:
            stop_reason = "no candidates left"
            break
        chosen.extend(new)
    info = {
        "criterion": cfg.design.criterion,
        "target_nrmse": cfg.design.target_nrmse,
        "budget": budget,
        "candidates": len(cand_pts),
        "runs": len(chosen),
        "stop": stop_reason,
        "history": history,
        "points": [cand_pts[j] for j in chosen],  # in the order they were added: step k used the first runs_k
    }
    write_json_atomic(directory / "adaptive.json", info)
    return finish(cfg, directory, store, plan, engine_version, n_computed, t0, report=report, extra={"adaptive": info})
