"""Root locus of the linear modal analysis (``modes --plot``): damping ratio against speed of the vehicle's modes.

One marker per mode and speed (:func:`trackdamage.analysis.modal.ModalModel.modes`), coloured by the dominant body's
kind and the mode's kind ("carbody lateral", "bogie yaw", "wheelset lateral", ...); modes are not tracked from one
speed to the next, so crossing branches stay honest. A damping ratio below zero is a linearly unstable mode.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError


def check_figure_path(path) -> Path:
    """InputError unless ``path`` ends in an image format matplotlib writes and its folder is not a file.

    Parameters
    ----------
    path : str or pathlib.Path
        The image file.

    Returns
    -------
    pathlib.Path
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.backend_bases import FigureCanvasBase

    p = Path(path)
    fmt = p.suffix.lower().lstrip(".")
    known = FigureCanvasBase.get_supported_filetypes()
    if fmt not in known:
        raise InputError(f"cannot write figure {str(p)!r}: unknown image format {p.suffix or '(none)'!r} "
                         f"(use one of {', '.join('.' + k for k in sorted(known))})")
    for parent in p.parents:
        if parent.exists():
            if not parent.is_dir():
                raise InputError(f"cannot write figure {str(p)!r}: {str(parent)!r} is not a folder")
            break
    return p


def plot_root_locus(results, path=None, title: str | None = None):
    """Damping ratio against speed of the vehicle-body modes of ``results`` (a list of
    :class:`trackdamage.analysis.modal.ModalResult`); saved to ``path`` if given. Returns the Figure.

    Parameters
    ----------
    results : list of ModalResult
        Modal results at several speeds.
    path : str or pathlib.Path, optional
        Image file to write.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from ..analysis.modal import VEHICLE_KINDS, body_kind
    from .maps import save_figure

    groups: dict[str, tuple[list, list]] = {}
    for res in results:
        for m in res.modes:
            kind = body_kind(m.body)
            if kind in VEHICLE_KINDS:
                v, z = groups.setdefault(f"{kind} {m.kind}", ([], []))
                v.append(res.speed_kmh)
                z.append(m.damping_ratio)
    fig, ax = plt.subplots(figsize=(10, 5))
    markers = "osD^v<>ph*"
    colours = plt.get_cmap("tab20").colors
    for k, (label, (v, z)) in enumerate(sorted(groups.items())):
        ax.plot(v, z, markers[k % len(markers)], ms=4, color=colours[k % len(colours)], label=label,
                linestyle="none")
    ax.axhline(0.0, color="0.2", lw=0.8)
    ax.set_xlabel("speed (km/h)")
    ax.set_ylabel("damping ratio ζ = −Re λ / |λ|")
    ax.set_title(title or "Root locus of the linear model (straight perfect track): ζ < 0 is unstable")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), title="dominant body, kind")
    fig.tight_layout()
    if path is not None:
        save_figure(fig, path)
    return fig
