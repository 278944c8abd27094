"""Design points of a campaign (Ye et al. 2021, Section 3.3 Step 1) turned into run configurations.

A design point is a mapping ``{input name: value}`` over the campaign's varied inputs; with the base run it gives one
:class:`~trackdamage.config.RunConfig`. The grid is the paper's own design (Section 4: 7 speeds x 9 flat lengths);
the uniform design (Xin et al. 2017, cited in Section 3.2) and Latin hypercube come from :mod:`trackdamage.surrogate`.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..config import RunConfig
from ..errors import InputError
from .config import CampaignConfig


@dataclass(frozen=True)
class PlannedRun:
    """One run of a campaign: its point on the design axes, its full configuration and its store key."""

    point: dict[str, Any]
    config: RunConfig
    run_id: str
    role: str = "design"  # "design" or "baseline" (added only to compute the indices)
    replicate: int = 0  # r of the seed base.seed + r
    point_id: str = ""  # run id of replicate 0 of the same point (the point's key in the aggregated table)

    def __post_init__(self):
        if not self.point_id:
            object.__setattr__(self, "point_id", self.run_id)


def design_points(cfg: CampaignConfig, *, kind: str | None = None, n: int | None = None) -> list[dict[str, Any]]:
    """The design's points, in a deterministic order (grid: last axis fastest).

    Parameters
    ----------
    cfg : CampaignConfig
        The validated campaign configuration.
    kind : str, optional
        Design kind overriding the configuration's.
    n : int, optional
        Number of points overriding the configuration's.

    Returns
    -------
    list of dict
        Input name -> value, in the input's unit (km/h, mm, ...).
    """
    kind = kind or cfg.design.kind
    axes = cfg.axes
    if kind == "grid":
        from ..preflight import check_run_count

        # counted before any level list is built: a 1e-7 mm step would otherwise fill the memory
        check_run_count(math.prod(cfg.vary[a].n_levels() for a in axes) * cfg.replicates,
                        what=f"the grid of {' x '.join(str(cfg.vary[a].n_levels()) for a in axes)} levels")
        levels = [cfg.vary[a].grid_levels() for a in axes]
        return [dict(zip(axes, combo)) for combo in itertools.product(*levels)]
    if kind == "list":
        return [_list_point(cfg, p, i) for i, p in enumerate(cfg.design.points or ())]
    if kind in ("uniform", "lhs"):
        n = n or cfg.design.n
        if n is None:
            raise InputError(f"design kind {kind!r} needs 'n'")
        from ..preflight import check_run_count

        check_run_count(n * cfg.replicates, what=f"the {kind} design of n = {n} points")
        unit = unit_design(kind, n, len(axes), cfg.design.seed)
        return scale_points(cfg, unit)
    if kind == "grid-corners":
        levels = [list(cfg.vary[a].bounds) for a in axes]
        pts = [dict(zip(axes, combo)) for combo in itertools.product(*levels)]
        centre = {a: float(np.mean(cfg.vary[a].bounds)) for a in axes}
        return pts + [centre]
    raise InputError(f"unknown design kind {kind!r}")


def unit_design(kind: str, n: int, dim: int, seed: int) -> np.ndarray:
    """``n`` points in the unit cube [0, 1]^dim from :mod:`trackdamage.surrogate` (uniform design or LHS).

    Parameters
    ----------
    kind : str
        ``"uniform"`` or ``"lhs"``.
    n : int
        Number of points.
    dim : int
        Dimension.
    seed : int
        Random seed.

    Returns
    -------
    numpy.ndarray
        (n, dim) points in [0, 1]^dim.
    """
    from .. import surrogate

    bounds = {f"x{k}": (0.0, 1.0) for k in range(dim)}
    if kind == "lhs":
        X = surrogate.latin_hypercube(n, bounds, seed=seed)
    else:
        X = surrogate.uniform_design(n, bounds, seed=seed)
    X = np.asarray(X[list(bounds)], dtype=float)
    if X.shape != (n, dim):
        raise InputError(f"{kind} design returned shape {X.shape}, expected {(n, dim)}")
    return X


def scale_points(cfg: CampaignConfig, unit: np.ndarray) -> list[dict[str, Any]]:
    """Map points of the unit cube onto the ranges of the varied inputs (rounded to 1e-6 of the range).

    Parameters
    ----------
    cfg : CampaignConfig
        The validated campaign configuration.
    unit : numpy.ndarray
        (n, d) points in [0, 1]^d.

    Returns
    -------
    list of dict
    """
    axes = cfg.axes
    pts = []
    for row in np.atleast_2d(unit):
        p = {}
        for a, u in zip(axes, row):
            lo, hi = cfg.vary[a].bounds
            x = lo + (hi - lo) * float(u)
            p[a] = float(round(x, 6))
        pts.append(p)
    return pts


def _list_point(cfg: CampaignConfig, p: Any, i: int) -> dict[str, Any]:
    axes = cfg.axes
    if isinstance(p, dict):
        unknown = set(p) - set(axes)
        if unknown:
            raise InputError(f"design.points[{i}]: {sorted(unknown)[0]!r} is not a varied input ({', '.join(axes)})")
        missing = set(axes) - set(p)
        if missing:
            raise InputError(f"design.points[{i}]: no value for {sorted(missing)[0]!r}")
        return {a: p[a] for a in axes}
    if isinstance(p, (list, tuple)):
        if len(p) != len(axes):
            raise InputError(f"design.points[{i}] = {list(p)!r} has {len(p)} values; [vary] has {len(axes)} ({', '.join(axes)})")
        return dict(zip(axes, p))
    raise InputError(f"design.points[{i}] = {p!r}: give a list in the order of [vary] or a table")


def replicate_configs(rc: RunConfig, n: int) -> list[RunConfig]:
    """The ``n`` replicates of a run: seeds ``rc.seed + r``, r = 0..n-1 (replicate 0 is ``rc`` itself, same run id).

    Parameters
    ----------
    rc : RunConfig
        The run configuration of replicate 0.
    n : int
        Number of replicates.

    Returns
    -------
    list of RunConfig
    """
    return [rc] + [rc.updated(seed=rc.seed + r) for r in range(1, n)]


def plan_runs(cfg: CampaignConfig, engine_version: str, points: list[dict[str, Any]] | None = None) -> list[PlannedRun]:
    """The runs of a campaign: ``cfg.replicates`` per design point (seeds base.seed + r), plus the baseline's
    replicates if the design does not contain it. In plan order: point by point, replicates together.

    Points that give the same configuration (hence the same run id) appear once.

    Parameters
    ----------
    cfg, engine_version
        Shared campaign parameters, described once in :mod:`trackdamage.campaign`.
    points : list of dict, optional
        Design points; default :func:`design_points`.

    Returns
    -------
    list of PlannedRun
    """
    base = cfg.base_run()
    pts = design_points(cfg) if points is None else points
    n = cfg.replicates
    runs: list[PlannedRun] = []
    seen: set[str] = set()
    for i, p in enumerate(pts):
        try:
            rc = base.updated(**p)
        except InputError as exc:
            raise InputError(f"design point {i} {p!r}: {exc}") from None
        pid = rc.run_id(engine_version)
        if pid in seen:
            continue
        for r, rcr in enumerate(replicate_configs(rc, n)):
            rid = pid if r == 0 else rcr.run_id(engine_version)
            seen.add(rid)
            runs.append(PlannedRun(point=dict(p), config=rcr, run_id=rid, replicate=r, point_id=pid))
    bl = cfg.baseline_run()
    bid = bl.run_id(engine_version)
    if bid not in seen:
        point = {a: bl.value_of(a) for a in cfg.axes}
        for r, rcr in enumerate(replicate_configs(bl, n)):
            rid = bid if r == 0 else rcr.run_id(engine_version)
            runs.append(PlannedRun(point=point, config=rcr, run_id=rid, role="baseline", replicate=r, point_id=bid))
    return runs
