"""Track geometry irregularities as functions of the distance s along the track: seeded synthesis and CSV input.

Sign conventions (used by the engine):

* ``s`` is the distance along the track in m, on a uniform grid starting at 0.
* Vertical values are rail-top heights, m, **positive = rail top UP**.
* Lateral values are rail positions, m, **positive = to the RIGHT in the direction of travel**.
* "left" / "right" are in the direction of travel (the paper's "1R" = right wheel of wheelset 1).
* Components: vertical level z_v (mean of the rails), cross-level (left minus right height difference Δh),
  alignment y_a (mean lateral position), gauge deviation g (positive = gauge wider). Then

      z_L = z_v + Δh/2,   z_R = z_v − Δh/2,   y_L = y_a − g/2,   y_R = y_a + g/2

  (a wider gauge moves the left rail to the left, i.e. negative y, and the right rail to the right).
  The ERRI/German cross-level spectrum is an angle φ (rad); Δh = 2 b φ with b = 0.75 m
  (:data:`~trackdamage.excitation.psd.HALF_CONTACT_DISTANCE`), so z_L,R = z_v ± b φ.

The irregularity is a function of s only: every wheel passing the same point sees the same rail.

Synthesis (one component): sum of cosines evaluated with an inverse real FFT,

    z(s) = Σ_k a_k cos(Ω_k s + θ_k),   Ω_k = k ΔΩ,  ΔΩ = 2π / P,   a_k = sqrt(2 ∫_bin_k S dΩ),

with the phases θ_k ~ U(0, 2π) drawn from a ``numpy.random.Generator`` seeded with the run seed. Deterministic
amplitudes: over one full period P the mean square is exactly Σ a_k²/2 = ∫_band S dΩ (one-sided S, see
:mod:`trackdamage.excitation.psd`), and at every point s the ensemble mean square over the phases is the same value.
The period P is at least ``MIN_PERIODS_OF_LONGEST_WAVE`` times the longest wavelength of the band, so that the band's
low edge is resolved by many bins; the run length is the first part of one period. Each bin's power is the integral
of S over the bin's intersection with the band (Gauss-Legendre), and the power of a bin that straddles a band edge
with its centre outside the band is given to the nearest in-band bin: no energy outside the band, total power exact.

Default band: 3 m to 150 m. Reasons: the ERRI B176 spectra describe track geometry as measured by recording cars,
whose evaluation ranges in EN 13848 / EN 14363 are D1 = 3-25 m, D2 = 25-70 m and D3 = 70-150 m; public tools that
synthesise the German spectra (e.g. TTB-2D) use 3-150 m. Shorter waves (rail roughness, corrugation) are a different
input. The band is a parameter (``band_m``).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
from scipy import fft as sp_fft

from ..errors import InputError
from ..validation import positive
from . import psd as _psd

#: The synthesis period is at least this many times the longest wavelength of the band (ΔΩ ≤ Ω_min / this).
MIN_PERIODS_OF_LONGEST_WAVE = 20
#: Default wavelength band, m (shortest, longest).
DEFAULT_BAND_M: tuple[float, float] = (3.0, 150.0)

_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)

PsdFunction = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class TrackIrregularity:
    """Rail geometry along the track on a uniform grid (see the module docstring for the sign conventions).

    Attributes: ``s`` (m, uniform, starting at 0), ``vertical_left``, ``vertical_right`` (m, positive = rail top up),
    ``lateral_left``, ``lateral_right`` (m, positive = to the right in the direction of travel), ``source`` (a short
    description: spec name and seed, or the CSV path).

    Outside [0, s[-1]] the values are held at the end values (``numpy.interp``); the engine should make the track
    long enough for every wheel.
    """

    s: np.ndarray
    vertical_left: np.ndarray
    vertical_right: np.ndarray
    lateral_left: np.ndarray
    lateral_right: np.ndarray
    source: str = ""

    def __post_init__(self) -> None:
        n = len(self.s)
        for name in ("vertical_left", "vertical_right", "lateral_left", "lateral_right"):
            arr = getattr(self, name)
            if len(arr) != n:
                raise InputError(f"{name} has {len(arr)} values but s has {n}")
        for name in ("s", "vertical_left", "vertical_right", "lateral_left", "lateral_right"):
            arr = np.ascontiguousarray(getattr(self, name), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def dx_m(self) -> float:
        """Grid spacing, m."""
        return float(self.s[1] - self.s[0]) if len(self.s) > 1 else 0.0

    @property
    def length_m(self) -> float:
        """Distance covered, m."""
        return float(self.s[-1])

    def vertical_at(self, s) -> tuple[np.ndarray, np.ndarray]:
        """(z_left, z_right) in m at distance(s) ``s`` (m), linear interpolation, vectorised.

        Parameters
        ----------
        s : float or array_like
            Distance along the track [m].

        Returns
        -------
        tuple of numpy.ndarray
            z_left, z_right [m].
        """
        x = np.asarray(s, dtype=float)
        return np.interp(x, self.s, self.vertical_left), np.interp(x, self.s, self.vertical_right)

    def lateral_at(self, s) -> tuple[np.ndarray, np.ndarray]:
        """(y_left, y_right) in m at distance(s) ``s`` (m), linear interpolation, vectorised.

        Parameters
        ----------
        s : float or array_like
            As in :meth:`vertical_at`.

        Returns
        -------
        tuple of numpy.ndarray
            y_left, y_right [m].
        """
        x = np.asarray(s, dtype=float)
        return np.interp(x, self.s, self.lateral_left), np.interp(x, self.s, self.lateral_right)


def _check_band(band_m, dx_m: float) -> tuple[float, float]:
    try:
        lam_min, lam_max = (float(band_m[0]), float(band_m[1]))
    except (TypeError, ValueError, IndexError):
        raise InputError(f"band_m must be (shortest, longest) wavelength in m, got {band_m!r}") from None
    if not (math.isfinite(lam_min) and math.isfinite(lam_max)) or lam_min <= 0.0 or lam_max <= lam_min:
        raise InputError(f"band_m must satisfy 0 < shortest < longest (m), got {band_m!r}")
    if lam_min < 4.0 * dx_m:
        raise InputError(
            f"shortest wavelength {lam_min} m needs at least 4 grid points per wave; dx_m={dx_m} m is too coarse"
        )
    return lam_min, lam_max


def synthesis_period_points(length_m: float, dx_m: float, band_m) -> int:
    """Number of grid points of one synthesis period (>= run length and >= MIN_PERIODS × longest wavelength).

    Parameters
    ----------
    length_m : float
        Run length [m].
    dx_m : float
        Grid spacing [m].
    band_m : tuple of float
        Wavelength band (shortest, longest) [m].

    Returns
    -------
    int
        Number of points [1].
    """
    lam_min, lam_max = _check_band(band_m, dx_m)
    n_run = int(round(length_m / dx_m)) + 1
    n_min = int(math.ceil(MIN_PERIODS_OF_LONGEST_WAVE * lam_max / dx_m))
    n = sp_fft.next_fast_len(max(n_run, n_min), real=True)
    return n + (n % 2)  # even, so that the rfft bins are k = 0..n/2


def band_bin_power(psd: PsdFunction, n_points: int, dx_m: float, band_m) -> tuple[np.ndarray, np.ndarray]:
    """Bin indices k and bin powers ∫_bin S dΩ (m² or rad²) of the band for a period of ``n_points`` × ``dx_m``.

    Bins are centred on Ω_k = k·2π/(n dx) with half-width ΔΩ/2; the integral is over the bin ∩ band, and the power
    of bins whose centre is outside the band is added to the nearest in-band bin.

    Parameters
    ----------
    psd : PsdFunction
        One-sided PSD S(Ω), Ω in rad/m (m²/(rad/m) or rad²/(rad/m)).
    n_points : int
        Number of points of the period [1].
    dx_m, band_m : float, tuple of float
        As in :func:`synthesis_period_points` (units there).

    Returns
    -------
    tuple of numpy.ndarray
        Bin indices k and bin powers (m² or rad²).
    """
    lam_min, lam_max = _check_band(band_m, dx_m)
    w_lo, w_hi = 2.0 * np.pi / lam_max, 2.0 * np.pi / lam_min
    d_omega = 2.0 * np.pi / (n_points * dx_m)
    k_first = int(math.floor(w_lo / d_omega - 0.5)) + 1  # first bin whose upper edge is above w_lo
    k_last = int(math.ceil(w_hi / d_omega + 0.5)) - 1  # last bin whose lower edge is below w_hi
    k_first, k_last = max(k_first, 1), min(k_last, n_points // 2 - 1)
    k = np.arange(k_first, k_last + 1)
    lo = np.maximum((k - 0.5) * d_omega, w_lo)
    hi = np.minimum((k + 0.5) * d_omega, w_hi)
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    nodes = mid[:, None] + half[:, None] * _GL_X[None, :]
    power = half * (np.asarray(psd(nodes), dtype=float) @ _GL_W)
    inside = (k * d_omega >= w_lo) & (k * d_omega <= w_hi)
    if not np.any(inside):
        raise InputError(f"band {band_m} m holds no frequency bin; use a longer run or a wider band")
    idx = np.flatnonzero(inside)
    power_in = power[idx].copy()
    for j in np.flatnonzero(~inside):  # straddling edge bins: give their in-band power to the nearest in-band bin
        power_in[0 if j < idx[0] else -1] += power[j]
    return k[idx], power_in


def synthesise_periodic_profile(
    psd: PsdFunction, n_points: int, dx_m: float, band_m, rng: np.random.Generator
) -> np.ndarray:
    """One full period (``n_points`` samples, spacing ``dx_m``) of a random-phase sum of cosines with PSD ``psd``.

    Its mean square over the period is exactly ∑ bin power = ∫_band S dΩ (one-sided S). Units follow ``psd``.

    Parameters
    ----------
    psd : PsdFunction
        One-sided PSD S(Ω), Ω in rad/m.
    n_points : int
        Number of samples of the period (even) [1].
    dx_m : float
        Grid spacing [m].
    band_m : tuple of float
        Wavelength band (shortest, longest) [m].
    rng : numpy.random.Generator
        Source of the random phases.

    Returns
    -------
    numpy.ndarray
        The profile (m or rad, after ``psd``).
    """
    if n_points % 2:
        raise InputError(f"n_points must be even, got {n_points}")
    k, power = band_bin_power(psd, n_points, dx_m, band_m)
    amplitude = np.sqrt(2.0 * power)
    phase = rng.uniform(0.0, 2.0 * np.pi, size=k.size)
    spec = np.zeros(n_points // 2 + 1, dtype=complex)
    spec[k] = 0.5 * n_points * amplitude * np.exp(1j * phase)
    return sp_fft.irfft(spec, n=n_points)


def synthesise_profile(psd: PsdFunction, length_m: float, dx_m: float, band_m, rng: np.random.Generator) -> np.ndarray:
    """Profile on s = 0, dx, ..., length (the first part of one synthesis period), units of ``psd``.

    Parameters
    ----------
    psd, dx_m, band_m, rng : PsdFunction, float, tuple of float, numpy.random.Generator
        As in :func:`synthesise_periodic_profile` (units there).
    length_m : float
        Profile length [m].

    Returns
    -------
    numpy.ndarray
        The profile (m or rad, after ``psd``).
    """
    n_run = int(round(length_m / dx_m)) + 1
    n = synthesis_period_points(length_m, dx_m, band_m)
    return synthesise_periodic_profile(psd, n, dx_m, band_m, rng)[:n_run]


# --- spectra by name ---------------------------------------------------------------------------------------------


def _spectra(spec: str) -> tuple[PsdFunction, PsdFunction, PsdFunction, PsdFunction, float]:
    """(vertical, cross-level, alignment, gauge) PSDs and the factor turning cross-level into a height difference."""
    if spec.startswith("erri-"):
        lvl = spec[5:]
        return (
            lambda w: _psd.erri_vertical_psd(w, lvl),
            lambda w: _psd.erri_cross_level_psd(w, lvl),
            lambda w: _psd.erri_alignment_psd(w, lvl),
            lambda w: _psd.erri_gauge_psd(w, lvl),
            2.0 * _psd.HALF_CONTACT_DISTANCE,  # angle → height difference
        )
    cls = int(spec[4:])
    return (
        lambda w: _psd.fra_vertical_psd(w, cls),
        lambda w: _psd.fra_cross_level_psd(w, cls),
        lambda w: _psd.fra_alignment_psd(w, cls),
        lambda w: _psd.fra_gauge_psd(w, cls),
        1.0,  # FRA cross-level is already a height difference
    )


SPEC_NAMES: tuple[str, ...] = ("erri-low", "erri-high", "none") + tuple(f"fra-{c}" for c in _psd.FRA_CLASSES)


def irregularity_components(
    spec: str, length_m: float, seed: int = 0, dx_m: float = 0.05, band_m=DEFAULT_BAND_M
) -> dict[str, np.ndarray]:
    """The four independent components on s = 0..length: ``vertical`` z_v (m), ``cross_level`` Δh (m, left minus
    right), ``alignment`` y_a (m), ``gauge`` g (m), plus ``s``. Each has its own random stream spawned from the seed
    (order: vertical, cross-level, alignment, gauge), so the components are independent and individually reproducible.

    Parameters
    ----------
    spec, length_m, seed, dx_m, band_m : str, float, int, float, tuple of float
        As in :func:`make_irregularity` (units there; ``"none"`` and a CSV path are not accepted here).

    Returns
    -------
    dict of numpy.ndarray
        The components [m] and ``s`` [m].
    """
    if spec not in SPEC_NAMES or spec == "none":
        raise InputError(f"unknown irregularity spectrum {spec!r}; valid: {', '.join(SPEC_NAMES)} or a CSV path")
    length_m = positive("length_m", length_m)
    dx_m = positive("dx_m", dx_m)
    seed_seq = np.random.SeedSequence(int(seed))
    streams = [np.random.default_rng(child) for child in seed_seq.spawn(4)]
    s_v, s_c, s_a, s_g, c_factor = _spectra(spec)
    n_run = int(round(length_m / dx_m)) + 1
    n = synthesis_period_points(length_m, dx_m, band_m)
    out = {
        "vertical": synthesise_periodic_profile(s_v, n, dx_m, band_m, streams[0])[:n_run],
        "cross_level": c_factor * synthesise_periodic_profile(s_c, n, dx_m, band_m, streams[1])[:n_run],
        "alignment": synthesise_periodic_profile(s_a, n, dx_m, band_m, streams[2])[:n_run],
        "gauge": synthesise_periodic_profile(s_g, n, dx_m, band_m, streams[3])[:n_run],
    }
    out["s"] = np.arange(n_run) * dx_m
    return out


#: most grid points of one realisation (each holds several float64 arrays and FFT work)
MAX_POINTS = 1e8


def make_irregularity(
    spec: str, length_m: float, seed: int = 0, dx_m: float = 0.05, band_m: tuple[float, float] = DEFAULT_BAND_M
) -> TrackIrregularity:
    """Rail irregularities for a run.

    ``spec``: ``"erri-low"`` | ``"erri-high"`` (ERRI B176 low/high disturbance, all four components),
    ``"fra-1"`` .. ``"fra-6"`` (FRA classes, secondary), ``"none"`` (perfect track), or the path of a CSV file
    (see :func:`read_irregularity_csv`). ``length_m``: track length (m) to cover from s = 0; ``seed``: random seed;
    ``dx_m``: grid spacing (m); ``band_m``: (shortest, longest) wavelength in m, default 3-150 m.

    Parameters
    ----------
    spec : str
        ``"erri-low"``, ``"erri-high"``, ``"fra-1"`` .. ``"fra-6"``, ``"none"``, or the path of a CSV file.
    length_m : float
        Track length to cover from s = 0 [m].
    seed : int, optional
        Random seed.
    dx_m : float, optional
        Grid spacing [m].
    band_m : tuple of float, optional
        Wavelength band (shortest, longest) [m].

    Returns
    -------
    TrackIrregularity
    """
    length_m = positive("length_m", length_m)
    dx_m = positive("dx_m", dx_m)
    if length_m / dx_m > MAX_POINTS:
        raise InputError(f"irregularity of {length_m:.3g} m at dx {dx_m:g} m is {length_m / dx_m:.3g} points; the "
                         f"limit is {MAX_POINTS:.0e} points ({MAX_POINTS * dx_m / 1e3:.0f} km at this dx)")
    spec_str = str(spec)
    if spec_str == "none":
        n_run = int(round(length_m / dx_m)) + 1
        zero = np.zeros(n_run)
        return TrackIrregularity(np.arange(n_run) * dx_m, zero, zero, zero, zero, source="none")
    if spec_str in SPEC_NAMES:
        c = irregularity_components(spec_str, length_m, seed, dx_m, band_m)
        lam_min, lam_max = _check_band(band_m, dx_m)
        return TrackIrregularity(
            s=c["s"],
            vertical_left=c["vertical"] + 0.5 * c["cross_level"],
            vertical_right=c["vertical"] - 0.5 * c["cross_level"],
            lateral_left=c["alignment"] - 0.5 * c["gauge"],
            lateral_right=c["alignment"] + 0.5 * c["gauge"],
            source=f"{spec_str} seed={int(seed)} band={lam_min:g}-{lam_max:g} m",
        )
    looks_like_path = spec_str.lower().endswith((".csv", ".txt")) or "/" in spec_str or "\\" in spec_str
    if looks_like_path or Path(spec_str).exists():
        return read_irregularity_csv(spec_str, length_m, dx_m)
    raise InputError(f"unknown irregularity spectrum {spec_str!r}; valid: {', '.join(SPEC_NAMES)} or a CSV path")


# --- CSV input --------------------------------------------------------------------------------------------------

_COLUMN_ALIASES = {
    "distance": ("distance", "s", "x", "position"),
    "left": ("left", "vertical_left", "z_left", "zl"),
    "right": ("right", "vertical_right", "z_right", "zr"),
    "lateral_left": ("lateral_left", "y_left", "yl"),
    "lateral_right": ("lateral_right", "y_right", "yr"),
}


def _column_key(name: str) -> str | None:
    base = name.strip().lower()
    for unit in ("_m", "[m]", "(m)", " m"):
        if base.endswith(unit):
            base = base[: -len(unit)].strip()
    for key, aliases in _COLUMN_ALIASES.items():
        if base in aliases:
            return key
    return None


def read_irregularity_csv(path, length_m: float, dx_m: float = 0.05) -> TrackIrregularity:
    """Read measured/external rail irregularities from a CSV file and resample them on s = 0, dx, ..., length.

    File format: comma-separated, columns ``distance`` (m, strictly increasing), ``left``, ``right`` (vertical rail
    irregularity in **metres**, positive = rail top up), optionally ``lateral_left``, ``lateral_right`` (m, positive =
    to the right in the direction of travel; zero if absent). An optional header line names the columns (names may
    carry a unit suffix such as ``distance_m``); without a header the columns are taken in that order. Lines starting
    with ``#`` are comments. The file must cover [0, length_m]. Resampling is linear.

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file (values in m).
    length_m : float
        Track length to cover from s = 0 [m].
    dx_m : float, optional
        Grid spacing of the resampled record [m].

    Returns
    -------
    TrackIrregularity
    """
    length_m = positive("length_m", length_m)
    dx_m = positive("dx_m", dx_m)
    p = Path(path)
    if not p.is_file():
        raise InputError(f"irregularity file {str(path)!r} does not exist")
    try:
        with p.open(newline="", encoding="utf-8") as fh:
            rows = [r for r in csv.reader(fh) if r and any(c.strip() for c in r) and not r[0].lstrip().startswith("#")]
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read irregularity file {str(path)!r}: {exc}") from None
    if not rows:
        raise InputError(f"irregularity file {str(path)!r} is empty")
    order = ["distance", "left", "right", "lateral_left", "lateral_right"]
    cols: dict[str, int]
    first = rows[0]
    try:
        [float(c) for c in first]
        cols = {key: i for i, key in enumerate(order[: len(first)])}
        data_rows = rows
    except ValueError:
        cols = {}
        for i, name in enumerate(first):
            key = _column_key(name)
            if key is not None:
                cols.setdefault(key, i)
        data_rows = rows[1:]
    missing = [c for c in ("distance", "left", "right") if c not in cols]
    if missing:
        raise InputError(f"irregularity file {str(path)!r} lacks column(s) {missing}; header was {first}")
    if len(data_rows) < 2:
        raise InputError(f"irregularity file {str(path)!r} needs at least 2 data rows, has {len(data_rows)}")
    values: dict[str, list[float]] = {k: [] for k in cols}
    for line_no, row in enumerate(data_rows, start=len(rows) - len(data_rows) + 1):
        where = f"irregularity file {str(path)!r}, row {line_no}"
        for key, i in cols.items():
            try:
                v = float(row[i])
            except (IndexError, ValueError):
                cell = row[i] if i < len(row) else "<missing>"
                raise InputError(f"{where}: bad {key} value {cell!r}") from None
            if not math.isfinite(v):
                raise InputError(f"{where}: {key} is {row[i]!r} (not finite)")
            values[key].append(v)
    dist = np.asarray(values["distance"])
    bad = np.flatnonzero(np.diff(dist) <= 0.0)
    if bad.size:
        j = int(bad[0])
        raise InputError(
            f"irregularity file {str(path)!r}: distance is not strictly increasing "
            f"({dist[j]!r} m followed by {dist[j + 1]!r} m)"
        )
    if dist[0] > 0.0 or dist[-1] < length_m:
        raise InputError(
            f"irregularity file {str(path)!r} covers {dist[0]:g}..{dist[-1]:g} m but the run needs 0..{length_m:g} m"
        )
    n_run = int(round(length_m / dx_m)) + 1
    s = np.arange(n_run) * dx_m
    zero = np.zeros(n_run)

    def res(key: str) -> np.ndarray:
        return np.interp(s, dist, np.asarray(values[key])) if key in values else zero

    return TrackIrregularity(
        s=s,
        vertical_left=res("left"),
        vertical_right=res("right"),
        lateral_left=res("lateral_left"),
        lateral_right=res("lateral_right"),
        source=str(path),
    )
