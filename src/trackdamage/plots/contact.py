"""The wheel and rail profiles in contact and the rolling-radius difference curve of a wheelset (``contact --plot``).

Panel (a): the right-hand wheel over its rail in track coordinates (lateral Y from the track centre line toward the
field side, height Z), for the centred wheelset and shifted by ±``shift`` toward the field and gauge side, each
wheel lowered onto the rail (rigid contact, :func:`trackdamage.contact.geometry.contact_points`) with its contact
point marked. Panel (b): Δr(y) = r_right − r_left of the symmetric wheelset against its lateral displacement
(:func:`trackdamage.contact.geometry.contact_geometry_table`), with the cone 2 y tan γe of the equivalent
conicity for comparison.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..contact.geometry import TrackPair, contact_geometry_table, contact_point, equivalent_conicity
from ..contact.geometry import _rail_track
from ..profiles.builtin import _wheel_entry, rail_head_limits, wheel_height


def wheel_on_rail_outline(pair: TrackPair, shift: float = 0.0, n: int = 1200):
    """(Y, Z) of the wheel profile lowered onto the rail at lateral shift ``shift`` [m], and its contact point
    (Y, Z) — rigid contact: the smallest vertical gap closed.

    Parameters
    ----------
    pair : TrackPair
        Wheel/rail pair.
    shift : float, optional
        Lateral wheel shift toward the field side [m].
    n : int, optional
        Number of outline points.
    """
    _, (_, ymin, ymax) = _wheel_entry(pair.wheel)
    yw = np.linspace(ymin, ymax, n)
    zw, _, _ = wheel_height(pair.wheel, yw)
    cp = contact_point(pair, shift)
    Y = pair.y_tape + shift + yw
    Z = zw - cp.gap
    _, Zc, _, _, _ = _rail_track(pair, cp.u_rail)
    return Y, Z, (cp.Y, float(Zc))


def plot_contact(pair: TrackPair, path: str | Path | None = None, shift: float = 0.004, y_max: float = 0.010,
                 amplitude: float = 0.003):
    """Draw panels (a) and (b) of the module docstring; save to ``path`` (PNG) if given. Returns the Figure.

    Parameters
    ----------
    pair : TrackPair
        Wheel/rail pair.
    path : str or pathlib.Path, optional
        PNG file to write.
    shift : float, optional
        Lateral shift of the shifted outlines [m].
    y_max : float, optional
        Largest wheelset displacement of the Δr(y) panel [m].
    amplitude : float, optional
        Amplitude of the equivalent conicity [m].

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.4))
    ue = rail_head_limits(pair.rail)
    u = np.linspace(-ue, ue, 1201)
    Yr, Zr, _, _, _ = _rail_track(pair, u)
    ax1.plot(Yr * 1e3, Zr * 1e3, color="0.2", lw=1.4, label=f"rail {pair.rail}")
    for s, colour in ((0.0, "C0"), (shift, "C3"), (-shift, "C2")):
        Y, Z, (yc, zc) = wheel_on_rail_outline(pair, s)
        keep = (Y > Yr.min() - 0.03) & (Y < Yr.max() + 0.03)
        ax1.plot(Y[keep] * 1e3, Z[keep] * 1e3, color=colour, lw=1.0,
                 label=f"wheel {pair.wheel}, shift {s * 1e3:+.0f} mm")
        ax1.plot([yc * 1e3], [zc * 1e3], "o", color=colour, ms=4)
    ax1.set_xlabel("lateral position from the track centre Y (mm)")
    ax1.set_ylabel("height Z (mm)")
    ax1.set_ylim(Zr.min() * 1e3 - 8.0, 22.0)
    ax1.set_xlim(Yr.min() * 1e3 - 25.0, Yr.max() * 1e3 + 20.0)
    ax1.set_aspect("equal", adjustable="box")
    ax1.set_title(f"(a) right wheel on its rail, 1:{1 / pair.inclination:.0f}" if pair.inclination else
                  "(a) right wheel on its rail, upright")
    ax1.legend(fontsize=7, loc="upper right")
    ys = np.arange(-y_max, y_max + 1e-12, 2.5e-4)
    t = contact_geometry_table(pair, ys)
    lam = equivalent_conicity(pair, amplitude)
    ax2.plot(ys * 1e3, t["delta_r"] * 1e3, color="C0", lw=1.2, label="Δr = r_right − r_left")
    ax2.plot(ys * 1e3, 2 * ys * lam * 1e3, color="0.5", lw=0.8, ls="--",
             label=f"2 y tan γe, tan γe = {lam:.3f} at {amplitude * 1e3:g} mm (EN 15302)")
    ax2.axhline(0.0, color="0.8", lw=0.6)
    ax2.set_xlabel("wheelset lateral displacement y (mm, + to the right)")
    ax2.set_ylabel("rolling-radius difference Δr (mm)")
    ax2.set_title(f"(b) {pair.wheel} on {pair.rail}, gauge {pair.gauge * 1e3:.0f} mm, "
                  f"flange back spacing {pair.flange_back_spacing * 1e3:.0f} mm", fontsize=9)
    ax2.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    if path is not None:
        from .maps import save_figure

        save_figure(fig, path)
    return fig
