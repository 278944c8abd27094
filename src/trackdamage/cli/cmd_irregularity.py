"""``trackdamage irregularity``: what an ERRI B176 level means in EN 13848 terms (band SDs, PSD RMS, quality class)."""

from __future__ import annotations

import json
import math

import typer

from ..errors import InputError
from . import app

#: (output name, TrackIrregularity attribute prefix, EN 13848-6 parameter, PSD kind of one rail)
_PARAMETERS = (
    ("level", "vertical", "longitudinal_level", "rail_level"),
    ("alignment", "lateral", "alignment", "rail_alignment"),
)
_NOT_AVAILABLE = "not available"


def _intersect(band, other):
    lo, hi = max(band[0], other[0]), min(band[1], other[1])
    return (lo, hi) if hi > lo else None


#: most grid points synthesised in one call (all seeds): each point holds a few float64 arrays and FFT work
MAX_POINTS = 2e7


def irregularity_report(level: str, length_m: float, n_seeds: int, speed_kmh: float) -> dict:
    """The report of the command as a dict (SI inputs except ``speed_kmh``; SDs in mm at this edge).

    Parameters
    ----------
    level : str
        ERRI B176 disturbance level, ``"low"`` or ``"high"``.
    length_m : float
        Track length [m].
    n_seeds : int
        Number of random realisations.
    speed_kmh : float
        Line speed for the quality class [km/h].

    Returns
    -------
    dict
    """
    import numpy as np

    from ..excitation import make_irregularity
    from ..excitation import psd as _psd
    from ..excitation.quality import (
        EN13848_BANDS_M,
        FILTER_DESCRIPTION,
        band_standard_deviation,
        psd_band_rms,
        quality_class,
        quality_class_row,
    )
    from ..params import load_track
    from ..simulation import IRREGULARITY_DX
    from ..units import KMH, MM
    from ..validation import positive

    _psd._level(level)
    length = positive("--length-m", length_m)
    speed = positive("--speed", speed_kmh) * KMH
    if isinstance(n_seeds, bool) or int(n_seeds) != n_seeds or n_seeds < 1:
        raise InputError(f"--seeds must be an integer >= 1, got {n_seeds!r}")
    longest = max(b[1] for b in EN13848_BANDS_M.values())
    if length < longest:
        raise InputError(f"--length-m must be at least the longest EN 13848 band wavelength ({longest:g} m), "
                         f"got {length_m!r}")
    points = length / IRREGULARITY_DX * int(n_seeds)
    if points > MAX_POINTS:
        raise InputError(f"--length-m {length_m:g} m x --seeds {n_seeds} at dx {IRREGULARITY_DX:g} m is {points:.3g} "
                         f"points; the limit is {MAX_POINTS:.0e} points (e.g. 100 km x 10 seeds)")
    synthesis_band = tuple(float(v) for v in load_track()["run"]["irregularity_band_m"])
    seeds = list(range(int(n_seeds)))
    realisations = [make_irregularity(f"erri-{level}", length, seed=s, dx_m=IRREGULARITY_DX, band_m=synthesis_band)
                    for s in seeds]

    results: dict = {}
    for name, attr, parameter, kind in _PARAMETERS:
        results[name] = {}
        for rail in ("left", "right"):
            per_band = {}
            for band_name, band in EN13848_BANDS_M.items():
                sd = np.array([band_standard_deviation(getattr(r, f"{attr}_{rail}"), r.dx_m, band)
                               for r in realisations])
                overlap = _intersect(band, synthesis_band)
                rms = psd_band_rms(level, kind, overlap) if overlap else 0.0
                row = quality_class_row(parameter, band_name, speed)
                per_band[band_name] = {
                    "sd_mm_mean": float(sd.mean()) / MM,
                    "sd_mm_std": float(sd.std(ddof=1)) / MM if sd.size > 1 else None,
                    "sd_mm_min": float(sd.min()) / MM,
                    "sd_mm_max": float(sd.max()) / MM,
                    "sd_mm_per_seed": [float(v) / MM for v in sd],
                    "psd_rms_mm": rms / MM,
                    "quality_class": (quality_class(parameter, band_name, float(sd.mean()), speed)
                                      if row else _NOT_AVAILABLE),
                    "quality_class_per_seed": ([quality_class(parameter, band_name, float(v), speed) for v in sd]
                                               if row else _NOT_AVAILABLE),
                    "quality_class_source": row["source"] if row else None,
                }
            results[name][rail] = per_band
    return {
        "level": level,
        "spectrum": f"erri-{level}",
        "length_m": length,
        "seeds": seeds,
        "dx_m": IRREGULARITY_DX,
        "synthesis_band_m": list(synthesis_band),
        "speed_kmh": float(speed_kmh),
        "bands_m": {k: list(v) for k, v in EN13848_BANDS_M.items()},
        "filter": FILTER_DESCRIPTION,
        "results": results,
    }


def _fmt(x) -> str:
    return "   -  " if x is None else f"{x:6.3f}"


@app.command()
def irregularity(
    level: str = typer.Option(..., "--level", help="ERRI B176 disturbance level: low or high."),
    length_m: float = typer.Option(1000.0, "--length-m", help="Length of each realisation [m]."),
    seeds: int = typer.Option(5, "--seeds", help="Number of realisations (seeds 0 .. N-1, as in simulate --seed)."),
    speed: float = typer.Option(90.0, "--speed", help="Line speed for the EN 13848-6 quality class [km/h]."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object."),
) -> None:
    """Standard deviations of level and alignment per rail in EN 13848 D1/D2, the ERRI PSD's RMS, quality class."""
    if not math.isfinite(length_m) or not math.isfinite(speed):
        raise InputError(f"--length-m and --speed must be finite, got {length_m!r} and {speed!r}")
    out = irregularity_report(level, length_m, seeds, speed)
    if as_json:
        typer.echo(json.dumps(out))
        return
    n = len(out["seeds"])
    syn = out["synthesis_band_m"]
    typer.echo(f"ERRI B176 {level}: {n} realisation(s) x {out['length_m']:g} m, dx {out['dx_m']:g} m, "
               f"synthesis band {syn[0]:g}-{syn[1]:g} m")
    typer.echo(f"bands (EN 13848-1): " + ", ".join(f"{k} {v[0]:g}-{v[1]:g} m" for k, v in out["bands_m"].items()))
    typer.echo(f"filter: {out['filter']}")
    typer.echo(f"SD in mm over the whole length: mean, std, min, max over the seeds; PSD = sqrt(integral of the "
               f"one-sided PSD over the band); class: EN 13848-6 at {out['speed_kmh']:g} km/h (of the mean SD)")
    typer.echo(f"{'parameter':10s} {'rail':5s} {'band':4s} {'mean':>6s} {'std':>6s} {'min':>6s} {'max':>6s} "
               f"{'PSD':>6s}  class")
    for name, rails in out["results"].items():
        for rail, bands in rails.items():
            for band, r in bands.items():
                typer.echo(f"{name:10s} {rail:5s} {band:4s} {_fmt(r['sd_mm_mean'])} {_fmt(r['sd_mm_std'])} "
                           f"{_fmt(r['sd_mm_min'])} {_fmt(r['sd_mm_max'])} {_fmt(r['psd_rms_mm'])}  "
                           f"{r['quality_class']}")
