"""Designs of experiments for the (flat length, speed, ...) campaign: full grid, Latin hypercube, uniform design.

The paper (Ye et al., Section 3.2) samples by the "uniform experimental design sampling principle" (Xin et al.,
2017). :func:`uniform_design` builds the classical good-lattice-point (GLP) uniform design of Fang & Wang
(K.-T. Fang, Y. Wang, *Number-theoretic Methods in Statistics*, Chapman & Hall, 1994, Ch. 1; K.-T. Fang, R. Li,
A. Sudjianto, *Design and Modeling for Computer Experiments*, Chapman & Hall/CRC, 2006, Section 3.3.3 and 3.5):
for n runs and generating vector h = (h₁, ..., h_s) with 1 <= h_j < n, gcd(h_j, n) = 1, the lattice
u_kj = k·h_j mod n (0 read as n), k = 1..n, and the design x_kj = (2u_kj − 1)/(2n). Among the candidate
generators the one with the smallest centred L2 discrepancy (Hickernell 1998; ``scipy.stats.qmc.discrepancy``
with ``method="CD"``) is kept. Every column of a GLP design is a permutation of the n levels (2i − 1)/(2n).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from ..errors import InputError

_MAX_EXHAUSTIVE = 4000  # candidate generating vectors tried exhaustively; beyond this, Korobov power generators


def full_grid(levels: Mapping[str, Sequence[float]]) -> pd.DataFrame:
    """Every combination of the given levels (first factor varies slowest), one column per factor.

    Parameters
    ----------
    levels : Mapping of str to sequence of float
        Factor name -> its distinct levels, in the factor's own unit.

    Returns
    -------
    pandas.DataFrame
    """
    if not isinstance(levels, Mapping) or not levels:
        raise InputError("levels must be a non-empty mapping {factor name: sequence of levels}")
    cols = {}
    for name, lv in levels.items():
        arr = _finite_1d(lv, f"levels[{name!r}]")
        if arr.size == 0:
            raise InputError(f"levels[{name!r}] is empty")
        if np.unique(arr).size != arr.size:
            raise InputError(f"levels[{name!r}] has repeated values {arr.tolist()}")
        cols[name] = arr
    rows = list(itertools.product(*cols.values()))
    return pd.DataFrame(rows, columns=list(cols))


def latin_hypercube(n: int, bounds: Mapping[str, tuple[float, float]], seed: int = 0) -> pd.DataFrame:
    """Random Latin hypercube of ``n`` points in the box ``bounds`` (``scipy.stats.qmc.LatinHypercube``, seeded).

    Parameters
    ----------
    n : int
        Number of points.
    bounds : Mapping of str to tuple of float
        Factor name -> (low, high), in the factor's own unit (e.g. mm, km/h).
    seed : int, optional
        Random seed.

    Returns
    -------
    pandas.DataFrame
    """
    from scipy.stats import qmc

    n = _count(n)
    names, lo, hi = _bounds(bounds)
    u = qmc.LatinHypercube(d=len(names), seed=seed).random(n)
    return pd.DataFrame(lo + u * (hi - lo), columns=names)


def coprimes(n: int) -> list[int]:
    """The integers 1 <= h < n with gcd(h, n) = 1 (for n = 1: [1]).

    Parameters
    ----------
    n : int
        A positive integer.

    Returns
    -------
    list of int
    """
    if n == 1:
        return [1]
    return [h for h in range(1, n) if math.gcd(h, n) == 1]


def glp_lattice(n: int, h: Sequence[int]) -> np.ndarray:
    """Good-lattice-point set in [0, 1]^s: x_kj = (2·u_kj − 1)/(2n), u_kj = k·h_j mod n (0 → n), k = 1..n.

    Parameters
    ----------
    n : int
        Number of points.
    h : sequence of int
        Generating vector.

    Returns
    -------
    numpy.ndarray
        (n, s) points in [0, 1]^s.
    """
    k = np.arange(1, n + 1)[:, None]
    u = (k * np.asarray(h, dtype=np.int64)[None, :]) % n
    u[u == 0] = n
    return (2.0 * u - 1.0) / (2.0 * n)


def centred_l2_discrepancy(x: np.ndarray) -> float:
    """Centred L2 discrepancy CD2 of points in [0, 1]^s (Hickernell 1998) via scipy.stats.qmc.discrepancy.

    Parameters
    ----------
    x : numpy.ndarray
        (n, s) points in [0, 1]^s.

    Returns
    -------
    float
        CD2 [1].
    """
    from scipy.stats import qmc

    return float(qmc.discrepancy(np.asarray(x, dtype=float), method="CD"))


def uniform_design_unit(n: int, s: int, seed: int = 0) -> tuple[np.ndarray, tuple[int, ...]]:
    """GLP uniform design U_n(n^s) in [0, 1]^s with minimum CD2; returns (points, generating vector h).

    The candidates are all s-subsets of the integers coprime to n when there are at most 4000 of them, else the
    Korobov power generators h = (1, a, a², ..., a^(s−1)) mod n for every a coprime to n (Fang et al. 2006,
    Section 3.3.3). ``seed`` only breaks the remaining case where s exceeds the number of coprimes (then columns
    repeat generators at random and the design is not a U-type design in every column pair).

    Parameters
    ----------
    n : int
        Number of runs.
    s : int
        Number of factors.
    seed : int, optional
        Random seed (only for s above the number of coprimes).

    Returns
    -------
    tuple
        Points (n, s) in [0, 1]^s and the generating vector h.
    """
    n = _count(n)
    if s < 1:
        raise InputError(f"the number of factors must be >= 1, got {s}")
    hs = coprimes(n)
    if len(hs) >= s:
        if math.comb(len(hs), s) <= _MAX_EXHAUSTIVE:
            cands = itertools.combinations(hs, s)
        else:
            cands = []
            for a in hs:
                h = tuple(sorted({pow(a, j, n) for j in range(s)}))
                if len(h) == s:
                    cands.append(h)
            if not cands:  # fall back to the first subsets
                cands = list(itertools.islice(itertools.combinations(hs, s), _MAX_EXHAUSTIVE))
    else:
        rng = np.random.default_rng(seed)
        cands = [tuple(int(v) for v in rng.choice(hs, size=s, replace=True)) for _ in range(64)]
    best, best_h, best_d = None, None, np.inf
    for h in cands:
        x = glp_lattice(n, h)
        d = centred_l2_discrepancy(x)
        if d < best_d - 1e-15:
            best, best_h, best_d = x, tuple(h), d
    return best, best_h


def uniform_design(n: int, bounds: Mapping[str, tuple[float, float]], seed: int = 0) -> pd.DataFrame:
    """Uniform design of ``n`` runs (GLP, minimum centred L2 discrepancy) scaled to ``bounds``.

    Each column takes the n levels low + (2i − 1)/(2n)·(high − low), i = 1..n, once each.

    Parameters
    ----------
    n : int
        Number of runs.
    bounds, seed : Mapping of str to tuple of float, int
        As in :func:`latin_hypercube` (units there).

    Returns
    -------
    pandas.DataFrame
    """
    n = _count(n)
    names, lo, hi = _bounds(bounds)
    x, _ = uniform_design_unit(n, len(names), seed=seed)
    return pd.DataFrame(lo + x * (hi - lo), columns=names)


# --------------------------------------------------------------------------------------------------------------------


def _finite_1d(v, name: str) -> np.ndarray:
    try:
        arr = np.asarray(v, dtype=float).ravel()
    except (TypeError, ValueError):
        raise InputError(f"{name} must be numbers, got {v!r}") from None
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be finite, got {arr.tolist()}")
    return arr


def _count(n) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise InputError(f"the number of runs n must be an integer >= 1, got {n!r}")
    return int(n)


def _bounds(bounds) -> tuple[list[str], np.ndarray, np.ndarray]:
    if not isinstance(bounds, Mapping) or not bounds:
        raise InputError("bounds must be a non-empty mapping {factor name: (low, high)}")
    names, lo, hi = [], [], []
    for name, b in bounds.items():
        arr = _finite_1d(b, f"bounds[{name!r}]")
        if arr.size != 2:
            raise InputError(f"bounds[{name!r}] must be (low, high), got {b!r}")
        if not arr[0] < arr[1]:
            raise InputError(f"bounds[{name!r}] must have low < high, got {b!r}")
        names.append(str(name))
        lo.append(arr[0])
        hi.append(arr[1])
    return names, np.array(lo), np.array(hi)
