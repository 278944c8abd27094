"""Fig. 9-style time histories of a run: vertical force (a) and wear number (b) of a wheel against distance, and for
a full-model (engine II) run a third panel (c) with the lateral force Y."""

from __future__ import annotations

from pathlib import Path


def plot_time_histories(dataset, wheel: str, path: str | Path | None = None, healthy: str | None = None):
    """Draw normal force (kN) and Tgamma (J/m) of ``wheel`` (and of ``healthy``, default the other wheel of the same
    wheelset) against the distance travelled, as the paper's Fig. 9; save to ``path`` (PNG) if given.

    Returns the matplotlib Figure.

    Parameters
    ----------
    dataset : xarray.Dataset
        The run's dataset (SI units).
    wheel : str
        Wheel to draw.
    path : str or pathlib.Path, optional
        Image file to write.
    healthy : str, optional
        Reference wheel drawn in grey.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    if healthy is None:
        healthy = wheel[0] + ("L" if wheel[1] == "R" else "R")
    s = dataset["distance"].values
    full = "lateral_force" in dataset
    fz = "vertical_force" if full else "normal_force"
    fig, axes = plt.subplots(3 if full else 2, 1, figsize=(8, 8.5 if full else 6), sharex=True)
    ax1, ax2 = axes[0], axes[1]
    for w, style in ((healthy, dict(color="0.6", lw=0.8)), (wheel, dict(color="C3", lw=0.9))):
        ax1.plot(s, dataset[fz].sel(wheel=w).values / 1e3, label=f"wheel {w}", **style)
        ax2.plot(s, dataset["tgamma"].sel(wheel=w).values, label=f"wheel {w}", **style)
        if full:
            axes[2].plot(s, dataset["lateral_force"].sel(wheel=w).values / 1e3, label=f"wheel {w}", **style)
    ax1.set_ylabel("vertical force (kN)")
    ax1.set_title(f"(a) vertical wheel-rail force, {dataset.attrs.get('speed_kmh', '?')} km/h, "
                  f"flat {dataset.attrs.get('flat_length_mm', '?')} mm")
    ax1.legend(loc="upper right")
    ax2.set_ylabel("wear number Tγ (J/m)")
    ax2.set_title("(b) wear number (Eq. 5, with spin)" if full else "(b) wear number (longitudinal part)")
    if full:
        axes[2].set_ylabel("lateral force Y (kN)")
        axes[2].set_title("(c) lateral wheel force on the rail, + toward the field side")
    axes[-1].set_xlabel("S, distance travelled (m)")
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=120)
        plt.close(fig)
    return fig
