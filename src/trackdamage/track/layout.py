"""Track layouts: the geometry a vehicle runs on, as functions of the distance s along the track.

A layout gives, at track positions s (m):

* ``curvature(s)``: 1/R (1/m), positive for a curve to the LEFT (the engine's y axis, ISO 8855), 0 on tangent track;
* ``cant(s)``: the cant angle (rad), positive with the right rail raised (the outer rail of a left-hand curve),
  = cant height / rail-centre distance (EN 13803 defines the cant height over 1500 mm for standard gauge);
* ``irregularity(s)``: the rail irregularities, a mapping with ``z_left``, ``z_right`` (vertical, m, + up) and
  ``y_left``, ``y_right`` (lateral, m, + left in the engine's axes).

The engine samples a layout on a uniform grid (:meth:`TrackLayout.tables`) into the layout table every model variant
reads (rows named as above, each variant reading the rows it declares). The straight track of the paper
(:class:`StraightTrack`: tangent, no cant, ERRI B176 irregularities) is one layout; a layout is one class plus a
registration (:func:`register_layout`). Curved layouts (tangent, transition, circular curve) are a later step; the
vertical variant is a tangent-track model and refuses a layout that curves or cants.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..errors import InputError

ROWS = ("z_left", "z_right", "y_left", "y_right", "curvature", "cant")


@dataclass(frozen=True)
class LayoutTables:
    """A layout sampled on the uniform grid s0 + i ds (m): ``rows`` name -> array (see :data:`ROWS`)."""

    s0: float
    ds: float
    rows: dict

    @property
    def n(self) -> int:
        return len(next(iter(self.rows.values())))

    @property
    def curves(self) -> bool:
        """True if the layout has curvature or cant anywhere."""
        return any(np.any(self.rows.get(k, 0.0) != 0.0) for k in ("curvature", "cant"))


class TrackLayout:
    """Base class of a track layout (module docstring): override ``curvature``, ``cant`` and ``irregularity``, or
    ``tables`` directly."""

    def curvature(self, s: np.ndarray) -> np.ndarray:
        """Curvature 1/R (1/m, + to the left) at track positions ``s`` (m).

        Parameters
        ----------
        s : numpy.ndarray
            Track positions [m].

        Returns
        -------
        numpy.ndarray
            Curvature [1/m].
        """
        return np.zeros_like(np.asarray(s, dtype=float))

    def cant(self, s: np.ndarray) -> np.ndarray:
        """Cant angle (rad, + right rail raised) at ``s`` (m).

        Parameters
        ----------
        s : numpy.ndarray
            As in :meth:`TrackLayout.curvature`.

        Returns
        -------
        numpy.ndarray
            Cant angle [rad].
        """
        return np.zeros_like(np.asarray(s, dtype=float))

    def irregularity(self, s: np.ndarray) -> dict:
        """Rail irregularities (m) at ``s`` (m): ``z_left``, ``z_right``, ``y_left``, ``y_right``.

        Parameters
        ----------
        s : numpy.ndarray
            As in :meth:`TrackLayout.curvature`.

        Returns
        -------
        dict of numpy.ndarray
            Irregularities [m].
        """
        z = np.zeros_like(np.asarray(s, dtype=float))
        return {"z_left": z, "z_right": z, "y_left": z, "y_right": z}

    def tables(self, length: float, ds: float) -> LayoutTables:
        """The layout sampled from s = 0 to at least ``length`` (m) every ``ds`` (m).

        Parameters
        ----------
        length : float
            Length of track to cover from s = 0 [m].
        ds : float
            Sampling step along the track [m].

        Returns
        -------
        LayoutTables
        """
        s = np.arange(int(np.ceil(length / ds)) + 1) * ds
        rows = dict(self.irregularity(s))
        rows["curvature"] = self.curvature(s)
        rows["cant"] = self.cant(s)
        return LayoutTables(0.0, ds, {k: np.ascontiguousarray(v, dtype=float) for k, v in rows.items()})


class StraightTrack(TrackLayout):
    """Tangent track without cant carrying a :class:`trackdamage.excitation.TrackIrregularity` (the paper's case).

    The excitation module's lateral irregularities are positive to the RIGHT; the engine's y is positive to the
    LEFT, so they are negated here, once.

    Parameters
    ----------
    irregularity : trackdamage.excitation.TrackIrregularity
        The rail irregularities (m) on their own track grid (m).
    """

    def __init__(self, irregularity):
        self.track_irregularity = irregularity

    def tables(self, length: float, ds: float) -> LayoutTables:
        """The irregularity's own grid and samples (no resampling), with zero curvature and cant.

        Parameters
        ----------
        length, ds : float
            As in :meth:`TrackLayout.tables`.

        Returns
        -------
        LayoutTables
        """
        irr = self.track_irregularity
        zero = np.zeros(len(irr.s))
        rows = {"z_left": np.asarray(irr.vertical_left), "z_right": np.asarray(irr.vertical_right),
                "y_left": -np.asarray(irr.lateral_left), "y_right": -np.asarray(irr.lateral_right),
                "curvature": zero, "cant": zero}
        return LayoutTables(float(irr.s[0]), irr.dx_m, rows)


def straight_track(config, length: float, dx: float, band_m) -> StraightTrack:
    """The built-in ``straight`` layout of a run: :func:`trackdamage.excitation.make_irregularity` of the run's
    ``irregularity`` and ``seed`` over ``length`` (m) on the grid ``dx`` (m), wavelength band ``band_m`` (m).

    Parameters
    ----------
    config : RunConfig
        The run configuration (its ``irregularity`` and ``seed``).
    length : float
        Length of the irregularity record [m].
    dx : float
        Sampling step [m].
    band_m : tuple of float
        Wavelength band (shortest, longest) [m].

    Returns
    -------
    StraightTrack
    """
    from ..excitation import make_irregularity

    return StraightTrack(make_irregularity(config.irregularity, length, seed=config.seed, dx_m=dx, band_m=band_m))


_LAYOUTS: dict[str, Callable] = {"straight": straight_track}


def register_layout(name: str, factory: Callable) -> None:
    """Make a layout available by name: ``factory(config, length, dx, band_m)`` returns a :class:`TrackLayout`.

    Parameters
    ----------
    name : str
        Layout name, as a run configuration gives it.
    factory : Callable
        ``factory(config, length, dx, band_m)`` -> :class:`TrackLayout`; length and dx in m, band_m a wavelength
        band in m.
    """
    if not callable(factory):
        raise InputError(f"register_layout({name!r}, ...): the factory must be callable")
    _LAYOUTS[name] = factory


def get_layout(name: str) -> Callable:
    """The factory of layout ``name``; InputError naming the valid ones if there is none.

    Parameters
    ----------
    name : str
        Registered layout name (e.g. ``"straight"``).

    Returns
    -------
    Callable
        The layout factory.
    """
    if name not in _LAYOUTS:
        raise InputError(f"unknown track layout {name!r}; valid: {', '.join(_LAYOUTS)}")
    return _LAYOUTS[name]


__all__ = ["LayoutTables", "ROWS", "StraightTrack", "TrackLayout", "get_layout", "register_layout", "straight_track"]
