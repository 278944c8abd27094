"""Built-in analytic profiles: S1002 wheel (EN 13715) and 60E1 / 60E2 rail heads (EN 13674-1).

Conventions: see :mod:`trackdamage.profiles` (y toward the field side, z up, metres).

Sources
-------
* S1002: the piecewise definition of EN 13715 (sections A–H, polynomial and circular pieces), coefficients as
  distributed with the DLR/Netter ``s1002(S)`` function and checked against the Manchester contact benchmark file
  ``MBench_S1002_v3.prw`` (CONTACT, E.A.H. Vollebregt, Apache-2.0): see the regression test.
* 60E1 / 60E2 heads: EN 13674-1 radii and junction abscissae (as encoded in ``rohrbecka/EN13674``,
  ``P60E1.swift`` / ``P60E2.swift``): 60E1 R300 – R80 – R13 – 1:20 flank; 60E2 R200 – R70 – R16 – R8 – 1:20 flank.
  Arc centres follow from tangency at the junctions (computed here, not copied).  Only the head's running surface
  and the first ~10 mm of the 1:20 flank are modelled (enough for tread and flange contact), not web and foot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError

__all__ = [
    "Profile",
    "WHEEL_PROFILES",
    "RAIL_HEADS",
    "s1002_radius_increase",
    "s1002",
    "wheel_height",
    "wheel_profile",
    "rail_head_height",
    "rail_profile",
    "rail_60e1",
    "rail_60e2",
]


@dataclass(frozen=True, eq=False)
class Profile:
    """A profile as points (y, z) in metres.

    ``kind`` is ``"wheel"`` or ``"rail"``; ``frame`` is ``"trackdamage"`` when the points follow the package
    convention and ``"file"`` when they are as stored in a file (see :func:`trackdamage.profiles.transform`).
    """

    name: str
    kind: str
    y: np.ndarray
    z: np.ndarray
    frame: str = "trackdamage"
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        y = np.asarray(self.y, dtype=float)
        z = np.asarray(self.z, dtype=float)
        if y.ndim != 1 or y.shape != z.shape or y.size < 2:
            raise InputError(f"profile {self.name!r}: y and z must be 1-D arrays of equal length >= 2")
        if not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
            raise InputError(f"profile {self.name!r}: non-finite coordinates")
        if self.kind not in ("wheel", "rail"):
            raise InputError(f"profile kind must be 'wheel' or 'rail', got {self.kind!r}")
        y.setflags(write=False)
        z.setflags(write=False)
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "z", z)


# ----------------------------------------------------------------------------------------------------------------
# S1002 (EN 13715).  S and F in mm; S from the tape circle, positive toward the field side; F = radius increase.
# ----------------------------------------------------------------------------------------------------------------

_AA, _BA = 1.364323640, 0.066666667
_POLY_B = np.array([0.0, -3.358537058e-02, 1.565681624e-03, -2.810427944e-05, 5.844240864e-08,
                    -1.562379023e-08, 5.309217349e-15, -5.957839843e-12, 2.646656573e-13])
_POLY_C = -np.array([4.320221063e03, 1.038384026e03, 1.065501873e02, 6.051367875, 2.054332446e-01,
                     4.169739389e-03, 4.687195829e-05, 2.252755540e-07])
_AD, _BD, _CD = 16.446, 13.0, 26.210665
_AE, _BE = 93.576667419, 2.747477419
_AF, _BF, _CF = 8.834924130, 20.0, 58.558326413
_AG, _BG, _CG = 16.0, 12.0, 55.0
_AH, _BH, _CH = 9.519259302, 20.5, 49.5
# section boundaries, mm (from field side to flange back)
_S_A_B = 32.15796
_S_B_C = -26.0
_S_C_D = -35.0
_S_D_E = -38.426669071
_S_E_F = -39.764473993
_S_F_G = -49.662510381
_S_G_H = -62.764705882
S1002_S_MIN_MM = -70.0  # flange back
S1002_S_MAX_MM = 60.0  # field-side end of the chamfer


def _poly(c: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    p = np.polynomial.polynomial
    return p.polyval(s, c), p.polyval(s, p.polyder(c)), p.polyval(s, p.polyder(c, 2))


def _circle_down(a: float, r: float, c: float, s: np.ndarray):
    """F = a - sqrt(r² - (s+c)²)."""
    q = np.sqrt(np.maximum(r * r - (s + c) ** 2, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        return a - q, (s + c) / q, r * r / q**3


def _circle_up(a: float, r: float, c: float, s: np.ndarray):
    """F = a + sqrt(r² - (s+c)²)."""
    q = np.sqrt(np.maximum(r * r - (s + c) ** 2, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        return a + q, -(s + c) / q, -r * r / q**3


def s1002_radius_increase(s_mm, derivatives: bool = False):
    """S1002 radius increase F(S) [mm] at lateral coordinate S [mm] (EN 13715 piecewise definition, sections A–H).

    S is measured from the tape circle, positive toward the field side (flange back at S = -70 mm);
    F is the increase of the wheel radius (positive toward the flange).  Valid for -70 <= S <= 60.
    With ``derivatives=True`` returns (F, dF/dS, d²F/dS²) (dimensionless and 1/mm).
    Source: EN 13715 S1002 (coefficients of the DLR/Netter s1002 function).

    Parameters
    ----------
    s_mm : float or array_like
        Lateral coordinate S from the tape circle, toward the field side [mm], in [-70, 60].
    derivatives : bool, optional
        Also return dF/dS [1] and d²F/dS² [1/mm].

    Returns
    -------
    numpy.ndarray or tuple of numpy.ndarray
        F [mm] (and its derivatives).
    """
    s = np.atleast_1d(np.asarray(s_mm, dtype=float))
    if not np.all(np.isfinite(s)):
        raise InputError(f"S1002 lateral coordinate must be finite, got {s_mm!r}")
    if np.any(s < S1002_S_MIN_MM - 1e-9) or np.any(s > S1002_S_MAX_MM + 1e-9):
        raise InputError(
            f"S1002 is defined for -70 mm <= S <= 60 mm; got S in [{s.min():.6g}, {s.max():.6g}] mm")
    f = np.empty_like(s)
    d1 = np.empty_like(s)
    d2 = np.empty_like(s)
    sections = [
        (s > _S_A_B, lambda x: (_AA - _BA * x, np.full_like(x, -_BA), np.zeros_like(x))),
        ((s <= _S_A_B) & (s >= _S_B_C), lambda x: _poly(_POLY_B, x)),
        ((s < _S_B_C) & (s >= _S_C_D), lambda x: _poly(_POLY_C, x)),
        ((s < _S_C_D) & (s >= _S_D_E), lambda x: _circle_down(_AD, _BD, _CD, x)),
        ((s < _S_D_E) & (s >= _S_E_F), lambda x: (-_AE - _BE * x, np.full_like(x, -_BE), np.zeros_like(x))),
        ((s < _S_E_F) & (s >= _S_F_G), lambda x: _circle_up(_AF, _BF, _CF, x)),
        ((s < _S_F_G) & (s >= _S_G_H), lambda x: _circle_up(_AG, _BG, _CG, x)),
        (s < _S_G_H, lambda x: _circle_up(_AH, _BH, _CH, x)),
    ]
    for mask, fun in sections:
        if np.any(mask):
            a, b, c = fun(s[mask])
            f[mask], d1[mask], d2[mask] = a, b, c
    if np.ndim(s_mm) == 0:
        f, d1, d2 = f[0], d1[0], d2[0]
    return (f, d1, d2) if derivatives else f


def _s1002_height(y):
    """z, dz/dy, d²z/dy² of the S1002 wheel in the package convention (y = S, z = -F, metres)."""
    f, d1, d2 = s1002_radius_increase(np.asarray(y, dtype=float) * 1e3, derivatives=True)
    return -f * 1e-3, -d1, -d2 * 1e3


WHEEL_PROFILES = {"S1002": (_s1002_height, S1002_S_MIN_MM * 1e-3, S1002_S_MAX_MM * 1e-3)}


def _wheel_entry(name: str):
    key = str(name).upper()
    if key not in WHEEL_PROFILES:
        raise InputError(f"unknown wheel profile {name!r}; known: {', '.join(sorted(WHEEL_PROFILES))}")
    return key, WHEEL_PROFILES[key]


def wheel_height(name: str, y):
    """Wheel surface height z(y) and its derivatives (z, dz/dy [-], d²z/dy² [1/m]) in the package convention.

    Parameters
    ----------
    name : str
        Name of the built-in wheel profile.
    y : float or array_like
        Lateral wheel-profile coordinate from the tape circle, toward the field side [m].

    Returns
    -------
    tuple of numpy.ndarray
        z [m], dz/dy [1], d²z/dy² [1/m].
    """
    _, (fun, ymin, ymax) = _wheel_entry(name)
    ya = np.asarray(y, dtype=float)
    if np.any(ya < ymin - 1e-12) or np.any(ya > ymax + 1e-12):
        raise InputError(f"wheel {name}: y outside [{ymin}, {ymax}] m")
    return fun(ya)


def wheel_profile(name: str = "S1002", n_points: int = 1301) -> Profile:
    """Sampled built-in wheel profile (y, z) [m] from the flange back to the field-side end.

    Parameters
    ----------
    name : str, optional
        Name of the built-in wheel profile.
    n_points : int, optional
        Number of sample points [1], at least 10.

    Returns
    -------
    Profile
    """
    key, (fun, ymin, ymax) = _wheel_entry(name)
    if int(n_points) < 10:
        raise InputError(f"n_points must be >= 10, got {n_points!r}")
    y = np.linspace(ymin, ymax, int(n_points))
    z, _, _ = fun(y)
    return Profile(key, "wheel", y, z, meta={"source": "EN 13715 piecewise definition"})


def s1002(n_points: int = 1301) -> Profile:
    """The S1002 wheel profile (EN 13715) sampled at ``n_points`` points; see :func:`s1002_radius_increase`.

    Parameters
    ----------
    n_points : int, optional
        Number of sample points [1].

    Returns
    -------
    Profile
        Coordinates in m.
    """
    return wheel_profile("S1002", n_points)


# ----------------------------------------------------------------------------------------------------------------
# Rail heads (EN 13674-1).  Built in mm, right half (y >= 0), crown at (0, 0), z up.
# ----------------------------------------------------------------------------------------------------------------

_FLANK_SLOPE = 20.0  # 1:20 flank: dz/dy = -20 (the head widens downward)
_FLANK_DEPTH_MM = 10.0  # modelled length of the flank below its start, vertical mm


@dataclass(frozen=True)
class _Arc:
    cy: float
    cz: float
    r: float
    y0: float
    y1: float


def _build_head(radii: list[float], junctions: list[float]):
    """Tangent chain of arcs: first arc centred on the axis below the crown, junction abscissae in mm.

    Returns (arcs, flank_start (y, z), y_end) with the last arc running until its slope reaches -20 (1:20 flank).
    """
    arcs = []
    cy, cz = 0.0, -radii[0]
    y0 = 0.0
    for i, r in enumerate(radii):
        if i < len(junctions):
            y1 = junctions[i]
        else:
            y1 = cy + r * _FLANK_SLOPE / math.sqrt(1.0 + _FLANK_SLOPE**2)
        arcs.append(_Arc(cy, cz, r, y0, y1))
        if i + 1 < len(radii):
            pz = cz + math.sqrt(r * r - (y1 - cy) ** 2)
            ny, nz = (y1 - cy) / r, (pz - cz) / r
            rn = radii[i + 1]
            cy, cz = y1 - rn * ny, pz - rn * nz
            y0 = y1
    last = arcs[-1]
    zf = last.cz + math.sqrt(last.r**2 - (last.y1 - last.cy) ** 2)
    y_end = last.y1 + _FLANK_DEPTH_MM / _FLANK_SLOPE
    return tuple(arcs), (last.y1, zf), y_end


_HEADS_MM = {
    "60E1": _build_head([300.0, 80.0, 13.0], [20.456 / 2, 52.053 / 2]),
    "60E2": _build_head([200.0, 70.0, 16.0, 8.0], [23.778 / 2, 48.913 / 2, 70.774 / 2]),
}
RAIL_HEADS = tuple(sorted(_HEADS_MM))


def _rail_entry(name: str):
    key = str(name).upper()
    if key == "UIC60":
        key = "60E1"
    if key not in _HEADS_MM:
        raise InputError(f"unknown rail profile {name!r}; known: {', '.join(RAIL_HEADS)} (UIC60 = 60E1)")
    return key, _HEADS_MM[key]


def rail_arc_centres_mm(name: str) -> list[tuple[float, float, float]]:
    """(radius, centre y, centre z) of the head arcs in mm, right half (for documentation and tests)."""
    _, (arcs, _, _) = _rail_entry(name)
    return [(a.r, a.cy, a.cz) for a in arcs]


def rail_head_height(name: str, y):
    """Upright rail head height z(y) and derivatives (z [m], dz/dy [-], d²z/dy² [1/m]), symmetric in y.

    Valid for |y| up to the end of the modelled flank (about 36.5 mm); EN 13674-1 head radii (module docstring).

    Parameters
    ----------
    name : str
        Name of the built-in rail profile.
    y : float or array_like
        Lateral coordinate from the crown [m].

    Returns
    -------
    tuple of numpy.ndarray
        z [m], dz/dy [1], d²z/dy² [1/m].
    """
    key, (arcs, (yf, zf), y_end) = _rail_entry(name)
    ya = np.atleast_1d(np.asarray(y, dtype=float))
    u = np.abs(ya) * 1e3
    if np.any(u > y_end + 1e-9) or not np.all(np.isfinite(u)):
        raise InputError(f"rail {key}: |y| must be <= {y_end * 1e-3:.6f} m")
    sgn = np.where(ya < 0, -1.0, 1.0)
    z = np.empty_like(u)
    d1 = np.empty_like(u)
    d2 = np.empty_like(u)
    done = np.zeros(u.shape, dtype=bool)
    for a in arcs:
        m = (~done) & (u <= a.y1 + 1e-12)
        if np.any(m):
            q = np.sqrt(np.maximum(a.r**2 - (u[m] - a.cy) ** 2, 1e-300))
            z[m] = a.cz + q
            d1[m] = -(u[m] - a.cy) / q
            d2[m] = -(a.r**2) / q**3
            done |= m
    m = ~done
    if np.any(m):
        z[m] = zf - _FLANK_SLOPE * (u[m] - yf)
        d1[m] = -_FLANK_SLOPE
        d2[m] = 0.0
    if np.ndim(y) == 0:
        return float(z[0]) * 1e-3, float(d1[0] * sgn[0]), float(d2[0]) * 1e3
    return z * 1e-3, d1 * sgn, d2 * 1e3


def rail_head_limits(name: str) -> float:
    """Largest |y| [m] covered by the built-in head description."""
    _, (_, _, y_end) = _rail_entry(name)
    return y_end * 1e-3


def rail_profile(name: str = "60E1", n_points: int = 1201) -> Profile:
    """Sampled built-in upright rail head (y, z) [m], crown at the origin, both halves.

    Parameters
    ----------
    name : str, optional
        Name of the built-in rail profile.
    n_points : int, optional
        Number of sample points [1], at least 10.

    Returns
    -------
    Profile
    """
    key, _ = _rail_entry(name)
    if int(n_points) < 10:
        raise InputError(f"n_points must be >= 10, got {n_points!r}")
    ye = rail_head_limits(key)
    y = np.linspace(-ye, ye, int(n_points))
    z, _, _ = rail_head_height(key, y)
    return Profile(key, "rail", y, z, meta={"source": "EN 13674-1 head radii"})


def rail_60e1(n_points: int = 1201) -> Profile:
    """60E1 (UIC60) rail head, upright (inclination is a track parameter).

    Parameters
    ----------
    n_points : int, optional
        Number of sample points [1].

    Returns
    -------
    Profile
    """
    return rail_profile("60E1", n_points)


def rail_60e2(n_points: int = 1201) -> Profile:
    """60E2 rail head, upright (inclination is a track parameter).

    Parameters
    ----------
    n_points : int, optional
        Number of sample points [1].

    Returns
    -------
    Profile
    """
    return rail_profile("60E2", n_points)
