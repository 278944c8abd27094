"""Track geometry quality in the standards' terms: band standard deviations, PSD band RMS, EN 13848-6 classes.

What a track engineer reads from a recording car is the **standard deviation (SD) of the longitudinal level and of
the alignment of each rail within a wavelength range**: D1 = 3 m < λ ≤ 25 m and D2 = 25 m < λ ≤ 70 m
(EN 13848-1, wavelength ranges of the longitudinal level and alignment; the same D1 is the range of the SD limit
values of EN 13848-5/-6). This module computes that number for a signal, the number the ERRI B176 spectra predict
for it, and the EN 13848-6 quality class it falls in.

Filter. :func:`band_pass` is an **ideal, zero-phase band-pass applied in the frequency domain** (FFT): gain 1 for
2π/λ_max ≤ Ω ≤ 2π/λ_min, gain 0 elsewhere, no phase shift. Before the FFT the record is extended by its mirror image
(even, half-sample symmetric extension, as in a type-II DCT), so that the periodic signal the FFT sees is continuous
at the record's ends: the end mismatch of a finite record would otherwise leak broadband power into the band. How it
differs from the standard: EN 13848-1 specifies the D ranges by wavelength and requires realisable filters for
recording cars (recursive filters with a finite transition band about each cut-off wavelength, whose exact template
we could not consult); ours has a transition band of zero width. The two agree for components well inside or well
outside the band and differ only for wavelengths near 3, 25 and 70 m; the difference was not quantified.

Sidedness and units follow :mod:`trackdamage.excitation.psd`: every PSD is one-sided per rad/m, so the variance in a
band is ∫ S dΩ over the band's positive Ω, the same convention the synthesis uses
(:mod:`trackdamage.excitation.irregularity`: a_k = √(2 ∫_bin S dΩ)).

Per-rail spectra. The synthesis builds the rails from independent components (irregularity module docstring):
z_L,R = z_v ± Δh/2 with Δh = 2b φ, and y_L,R = y_a ∓ g/2. The level of one rail therefore has the PSD
S_v + b² S_φ (S_φ the cross-level angle spectrum) and the alignment of one rail S_a + S_g/4; these are the kinds
``"rail_level"`` and ``"rail_alignment"`` of :func:`psd_band_rms`.
"""

from __future__ import annotations

import functools
import math
import tomllib
from importlib import resources
from typing import Any, Callable

import numpy as np
from scipy.integrate import quad

from ..errors import InputError
from ..units import KMH, MM
from ..validation import finite, positive
from . import psd as _psd

#: EN 13848-1 wavelength ranges (shortest, longest) in m: D1 = 3 m < λ ≤ 25 m, D2 = 25 m < λ ≤ 70 m.
EN13848_BANDS_M: dict[str, tuple[float, float]] = {"D1": (3.0, 25.0), "D2": (25.0, 70.0)}

#: one-line description of the filter of :func:`band_pass` (for reports)
FILTER_DESCRIPTION = (
    "ideal zero-phase band-pass by FFT of the mirror-extended record (gain 1 in the band, 0 outside; "
    "EN 13848-1's realisable filters have a finite transition band about each cut-off wavelength)"
)

QUALITY_CLASS_FILE = "en13848_6_quality_classes.toml"
QUALITY_PARAMETERS = ("longitudinal_level", "alignment")


def _band(band_m) -> tuple[float, float]:
    try:
        lam_min, lam_max = float(band_m[0]), float(band_m[1])
    except (TypeError, ValueError, IndexError):
        raise InputError(f"band_m must be (shortest, longest) wavelength in m, got {band_m!r}") from None
    if not (math.isfinite(lam_min) and math.isfinite(lam_max)) or lam_min <= 0.0 or lam_max <= lam_min:
        raise InputError(f"band_m must satisfy 0 < shortest < longest (m), got {band_m!r}")
    return lam_min, lam_max


def band_pass(signal, dx_m: float, band_m) -> np.ndarray:
    """The part of ``signal`` (uniform grid, spacing ``dx_m`` in m) with wavelengths in ``band_m`` = (λ_min, λ_max).

    Ideal zero-phase band-pass by FFT of the even (mirror) extension of the record; see the module docstring for
    the filter and how it differs from EN 13848-1's. Needs λ_min ≥ 2 dx (Nyquist) and a record at least λ_max long.
    Returns an array of the same length and units as ``signal``; its mean is ~0 (the DC bin is outside every band).

    Parameters
    ----------
    signal : array_like
        Uniformly sampled record (any unit, e.g. m).
    dx_m : float
        Grid spacing [m].
    band_m : tuple of float
        Wavelength band (λ_min, λ_max) [m].

    Returns
    -------
    numpy.ndarray
        Band-passed record, unit of ``signal``.
    """
    x = np.asarray(signal, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise InputError(f"signal must be a 1-D array of at least 2 samples, got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise InputError(f"signal has {int(np.count_nonzero(~np.isfinite(x)))} non-finite value(s)")
    dx = positive("dx_m", dx_m)
    lam_min, lam_max = _band(band_m)
    if lam_min < 2.0 * dx:
        raise InputError(f"shortest wavelength {lam_min:g} m is below the Nyquist wavelength 2*dx = {2 * dx:g} m")
    record = (x.size - 1) * dx
    if record < lam_max:
        raise InputError(f"record of {record:g} m is shorter than the longest wavelength of the band ({lam_max:g} m)")
    n = x.size
    ext = np.concatenate([x, x[::-1]])
    spec = np.fft.rfft(ext)
    omega = 2.0 * np.pi * np.fft.rfftfreq(2 * n, dx)
    keep = (omega >= 2.0 * np.pi / lam_max) & (omega <= 2.0 * np.pi / lam_min)
    return np.fft.irfft(np.where(keep, spec, 0.0), n=2 * n)[:n]


def band_standard_deviation(signal, dx_m: float, band_m) -> float:
    """Standard deviation of ``signal`` within the wavelength band ``band_m`` (m), in the signal's units.

    σ = √( (1/n) Σ (y_i − ȳ)² ) of the band-passed signal y (:func:`band_pass`), over the whole record: the SD of
    EN 13848-6 (there computed per track section, typically 200 m) for one section as long as the record. Use
    :data:`EN13848_BANDS_M` ``["D1"]`` / ``["D2"]`` for the EN 13848-1 ranges.

    Parameters
    ----------
    signal, dx_m, band_m : array_like, float, tuple of float
        As in :func:`band_pass` (units there).

    Returns
    -------
    float
        Standard deviation, unit of ``signal``.
    """
    return float(np.std(band_pass(signal, dx_m, band_m)))


# --- the same number from the spectrum --------------------------------------------------------------------------

PSD_KINDS = ("vertical", "cross_level", "alignment", "gauge", "rail_level", "rail_alignment")


def _psd_of_kind(level: str, kind: str) -> Callable[[np.ndarray], np.ndarray]:
    _psd._level(level)  # validates the level (InputError naming it)
    b2 = _psd.HALF_CONTACT_DISTANCE**2
    table: dict[str, Callable[[np.ndarray], np.ndarray]] = {
        "vertical": lambda w: _psd.erri_vertical_psd(w, level),
        # the height difference Δh = 2bφ: PSD (2b)² S_φ
        "cross_level": lambda w: 4.0 * b2 * _psd.erri_cross_level_psd(w, level),
        "alignment": lambda w: _psd.erri_alignment_psd(w, level),
        "gauge": lambda w: _psd.erri_gauge_psd(w, level),
        # one rail: z_v ± bφ  ->  S_v + b² S_φ
        "rail_level": lambda w: _psd.erri_vertical_psd(w, level) + b2 * _psd.erri_cross_level_psd(w, level),
        # one rail: y_a ∓ g/2  ->  S_a + S_g / 4
        "rail_alignment": lambda w: _psd.erri_alignment_psd(w, level) + 0.25 * _psd.erri_gauge_psd(w, level),
    }
    try:
        return table[kind]
    except (KeyError, TypeError):
        raise InputError(f"unknown PSD kind {kind!r}; valid: {', '.join(PSD_KINDS)}") from None


def psd_band_rms(level: str, kind: str, band_m) -> float:
    """RMS √(∫_band S(Ω) dΩ) of the ERRI B176 irregularity ``kind`` at disturbance ``level`` in the band (m).

    ``level``: ``"low"`` | ``"high"``; ``kind``: ``"vertical"`` (z_v), ``"cross_level"`` (height difference Δh, m),
    ``"alignment"`` (y_a), ``"gauge"`` (g), ``"rail_level"`` (level of one rail, z_v ± Δh/2) or ``"rail_alignment"``
    (alignment of one rail, y_a ∓ g/2). Result in m. One-sided S per rad/m over Ω = 2π/λ_max .. 2π/λ_min (the
    synthesis's convention, :mod:`trackdamage.excitation.psd`), integrated by adaptive quadrature (QUADPACK).
    Spectra: ORE/ERRI B176 "German" forms as implemented in :mod:`trackdamage.excitation.psd`.

    Parameters
    ----------
    level : str
        ``"low"`` or ``"high"``.
    kind : str
        The irregularity component (list above).
    band_m : tuple of float
        Wavelength band (λ_min, λ_max) [m].

    Returns
    -------
    float
        RMS [m].
    """
    fn = _psd_of_kind(level, kind)
    lam_min, lam_max = _band(band_m)
    w_lo, w_hi = 2.0 * np.pi / lam_max, 2.0 * np.pi / lam_min
    var, _ = quad(lambda w: float(fn(np.asarray(w))), w_lo, w_hi, limit=200, epsabs=0.0, epsrel=1e-10)
    return math.sqrt(var)


# --- EN 13848-6 quality classes ---------------------------------------------------------------------------------


@functools.lru_cache(maxsize=1)
def quality_classes() -> dict[str, Any]:
    """The packaged EN 13848-6 class table (``data/en13848_6_quality_classes.toml``), checked, limits in **m**.

    Returns ``{"classes": [...], "rows": {(parameter, band): [row, ...]}}`` with each row
    ``{"speed_above_m_s", "speed_up_to_m_s", "upper_limits_m", "source"}``. The file's header gives the provenance;
    only the rows found in public sources are shipped (see README). Cached: do not modify the result.
    """
    raw = resources.files("trackdamage.data").joinpath(QUALITY_CLASS_FILE).read_text(encoding="utf-8")
    table = tomllib.loads(raw)
    classes = list(table["classes"])
    rows: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for parameter in QUALITY_PARAMETERS:
        for band, entries in table.get(parameter, {}).items():
            out = []
            for e in entries:
                limits = [float(v) * MM for v in e["upper_limits_mm"]]
                if len(limits) != len(classes) - 1 or any(b <= a for a, b in zip(limits, limits[1:])):
                    raise InputError(f"{QUALITY_CLASS_FILE}: {parameter}.{band} limits {e['upper_limits_mm']} "
                                     f"must be {len(classes) - 1} increasing values")
                out.append({
                    "speed_above_m_s": float(e["speed_above_kmh"]) * KMH,
                    "speed_up_to_m_s": float(e["speed_up_to_kmh"]) * KMH,
                    "upper_limits_m": limits,
                    "source": str(e["source"]),
                })
            rows[(parameter, band)] = out
    return {"classes": classes, "rows": rows}


def quality_class_row(parameter: str, band: str, speed_m_s: float) -> dict[str, Any] | None:
    """The table row for ``parameter`` (``"longitudinal_level"`` | ``"alignment"``), ``band`` (``"D1"``, ...) at
    line speed ``speed_m_s`` (m/s), or ``None`` where the table has none (see :func:`quality_classes`).

    Parameters
    ----------
    parameter : str
        ``"longitudinal_level"`` or ``"alignment"``.
    band : str
        Wavelength band name, e.g. ``"D1"``.
    speed_m_s : float
        Line speed [m/s].

    Returns
    -------
    dict or None
    """
    if parameter not in QUALITY_PARAMETERS:
        raise InputError(f"unknown track geometry parameter {parameter!r}; valid: {', '.join(QUALITY_PARAMETERS)}")
    v = positive("speed_m_s", speed_m_s)
    tol = 1e-9 * v  # a speed given in km/h lands on its range edge despite the km/h -> m/s rounding
    for row in quality_classes()["rows"].get((parameter, band), []):
        if row["speed_above_m_s"] + tol < v <= row["speed_up_to_m_s"] + tol:
            return row
    return None


def quality_class(parameter: str, band: str, sd_m: float, speed_m_s: float) -> str | None:
    """EN 13848-6 quality class (``"A"`` .. ``"E"``) of a standard deviation ``sd_m`` (m) of ``parameter`` in
    ``band`` at line speed ``speed_m_s`` (m/s); ``None`` where the packaged table has no values (e.g. alignment).

    Class A is SD < first limit, then B, C, D up to their limits, E above the last (EN 13848-6:2014 as reproduced in
    the source named in the data file).

    Parameters
    ----------
    parameter, band : str
        As in :func:`quality_class_row`.
    sd_m : float
        Standard deviation of the parameter in the band [m].
    speed_m_s : float
        Line speed [m/s].

    Returns
    -------
    str or None
        ``"A"`` .. ``"E"``.
    """
    sd = finite("sd_m", sd_m)
    if sd < 0.0:
        raise InputError(f"sd_m must be >= 0, got {sd_m!r}")
    row = quality_class_row(parameter, band, speed_m_s)
    if row is None:
        return None
    classes = quality_classes()["classes"]
    limits = row["upper_limits_m"]
    if sd < limits[0]:
        return classes[0]
    for cls, upper in zip(classes[1:], limits[1:]):
        if sd <= upper:
            return cls
    return classes[-1]
