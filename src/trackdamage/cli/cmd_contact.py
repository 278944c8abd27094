"""``trackdamage contact``: nominal wheel–rail contact of a centred wheelset (geometry, Hertz, Kalker, conicity)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Optional

import typer

from ..errors import InputError
from . import app


def parse_inclination(text: str) -> float:
    """'1:40' -> 0.025; '0.025' -> 0.025; '0' -> 0.0.

    Parameters
    ----------
    text : str
        Inclination as ``"1:n"`` or a slope.

    Returns
    -------
    float
        Slope [1].
    """
    t = str(text).strip()
    try:
        if ":" in t:
            num, den = t.split(":", 1)
            num_f, den_f = float(num), float(den)
            if den_f == 0 or not math.isfinite(num_f / den_f):
                raise ValueError
            value = num_f / den_f
        else:
            value = float(t)
    except ValueError:
        raise InputError(f"inclination must look like 1:40 or 0.025, got {text!r}") from None
    if not math.isfinite(value):
        raise InputError(f"inclination must be finite, got {text!r}")
    return value


@app.command()
def contact(
    wheel: str = typer.Option("S1002", "--wheel", help="Wheel profile (built-in): S1002."),
    rail: str = typer.Option("60E2", "--rail", help="Rail profile (built-in): 60E1 (UIC60) or 60E2."),
    inclination: str = typer.Option("1:40", "--inclination", help="Rail inclination, e.g. 1:40, 1:20 or 0."),
    gauge_mm: float = typer.Option(1435.0, "--gauge-mm", help="Track gauge, 14 mm below the rail top [mm]."),
    wheel_radius_mm: float = typer.Option(625.0, "--wheel-radius-mm", help="Nominal wheel radius [mm]."),
    load_kn: float = typer.Option(100.0, "--load-kN", help="Wheel load [kN]."),
    flange_back_mm: float = typer.Option(1360.0, "--flange-back-mm", help="Flange back spacing [mm]."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object."),
    plot: Optional[Path] = typer.Option(None, "--plot",
                                        help="Draw the profiles in contact and the rolling-radius difference curve "
                                             "to this figure (.png, .pdf, .svg)."),
) -> None:
    """Nominal contact of a centred wheelset: rolling radius, contact angle, Hertz ellipse, C_H, p0, conicity."""
    from ..contact.geometry import equivalent_conicity, track_pair
    from ..contact.nominal import nominal_contact
    from ..preflight import PLOT_FORMATS, check_output_path
    from ..validation import positive

    if plot is not None:  # before any work
        check_output_path(plot, PLOT_FORMATS, "--plot")
    incl = parse_inclination(inclination)
    gauge = positive("--gauge-mm", gauge_mm) * 1e-3
    radius = positive("--wheel-radius-mm", wheel_radius_mm) * 1e-3
    load = positive("--load-kN", load_kn) * 1e3
    fbs = positive("--flange-back-mm", flange_back_mm) * 1e-3
    nc = nominal_contact(wheel, rail, incl, gauge, radius, load, flange_back_spacing=fbs)
    pair = track_pair(wheel, rail, incl, gauge, fbs, radius)
    conicity = equivalent_conicity(pair, 0.003)
    out = {
        "wheel": wheel.upper(),
        "rail": rail.upper(),
        "inclination": incl,
        "gauge_mm": gauge * 1e3,
        "load_kN": load / 1e3,
        "rolling_radius_mm": nc.rolling_radius * 1e3,
        "contact_angle_deg": math.degrees(nc.contact_angle),
        "a_mm": nc.a * 1e3,
        "b_mm": nc.b * 1e3,
        "C_H": nc.C_H,
        "p0_MPa": nc.p0 / 1e6,
        "C11": nc.C11,
        "C22": nc.C22,
        "C23": nc.C23,
        "equivalent_conicity": conicity,
        "equivalent_conicity_amplitude_mm": 3.0,
    }
    if plot is not None:
        from ..plots.contact import plot_contact

        try:
            plot.parent.mkdir(parents=True, exist_ok=True)
            plot_contact(pair, plot)
        except (OSError, ValueError) as exc:  # e.g. an image format matplotlib does not know
            raise InputError(f"cannot write {plot}: {exc}") from None
        out["plot"] = str(plot)
    if as_json:
        typer.echo(json.dumps(out))
        return
    units = {"C_H": "N/m^1.5"}
    for k, v in out.items():
        if isinstance(v, float):
            typer.echo(f"{k:34s} {v:.6g} {units.get(k, '')}".rstrip())
        else:
            typer.echo(f"{k:34s} {v}")
