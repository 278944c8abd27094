"""The built-in curved layout: tangent, a clothoid transition with a linear cant ramp, and a circular curve.

Geometry (Iwnicki (ed.), *Handbook of Railway Vehicle Dynamics*, CRC 2006, ch. 8; EN 13803 for the terms): along the
track position s (m) the curvature kappa (1/m, + for a curve to the left) is 0 up to the start of the transition
s0, grows linearly over the transition length L (a clothoid: curvature proportional to length) and is 1/R beyond;
the cant rises linearly with it (a straight cant ramp) to the cant h (mm) of the circular curve. The cant angle is
asin(h / 1500 mm): EN 13803 gives cant as the height difference of the rails over 1500 mm for standard gauge; it is
+ with the right rail raised, i.e. the outer rail of a left-hand curve. The run's irregularity (ERRI B176 or a
file) lies on top, as on the straight track.

Cant deficiency (EN 13803): I = 1500 V^2 / (g R) - h (mm), the cant the speed V would need for no lateral
acceleration in the track plane, minus the cant present; the balance speed V_b = sqrt(g R tan(asin(h/1500))).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from .layout import LayoutTables, StraightTrack, TrackLayout, register_layout, straight_track

#: rail-centre distance over which cant is measured (m): 1500 mm for standard gauge (EN 13803)
CANT_BASE = 1.5
#: default transition: CHOICE: a cant ramp of 2 mm per metre (a moderate ramp; check the design rules that apply),
#: and at least 20 m
DEFAULT_CANT_RAMP_MM_PER_M = 2.0
MIN_TRANSITION_M = 20.0


def default_transition_m(cant_mm: float) -> float:
    """Default transition length (m) for a curve with cant ``cant_mm`` (mm): the cant ramp of
    :data:`DEFAULT_CANT_RAMP_MM_PER_M`, at least :data:`MIN_TRANSITION_M`.

    Parameters
    ----------
    cant_mm : float
        Cant of the circular curve (mm).
    """
    return max(MIN_TRANSITION_M, cant_mm / DEFAULT_CANT_RAMP_MM_PER_M)


def cant_angle(cant_mm: float) -> float:
    """Cant angle (rad) of a cant of ``cant_mm`` (mm) over the rail-centre distance :data:`CANT_BASE`.

    Parameters
    ----------
    cant_mm : float
        Cant height (mm), 0 <= cant_mm < 1500.
    """
    return math.asin(cant_mm * 1e-3 / CANT_BASE)


def cant_deficiency_mm(speed: float, radius: float, cant_mm: float, gravity: float = 9.81) -> float:
    """Cant deficiency I = 1500 V^2 / (g R) - h (mm; EN 13803): negative is cant excess; 0 on tangent track.

    Parameters
    ----------
    speed : float
        Speed V (m/s).
    radius : float
        Curve radius R (m); 0 or less: tangent track.
    cant_mm : float
        Cant h (mm).
    gravity : float
        g (m/s^2).
    """
    if radius <= 0.0:
        return 0.0
    return CANT_BASE * 1e3 * speed * speed / (gravity * radius) - cant_mm


def balance_speed(radius: float, cant_mm: float, gravity: float = 9.81) -> float:
    """Speed (m/s) at which the track plane carries no lateral acceleration: g tan(c) = V^2 / R.

    Parameters
    ----------
    radius : float
        Curve radius R (m).
    cant_mm : float
        Cant h (mm).
    gravity : float
        g (m/s^2).
    """
    return math.sqrt(gravity * radius * math.tan(cant_angle(cant_mm)))


class CurvedTrack(TrackLayout):
    """Tangent up to ``start`` (m), a clothoid with a linear cant ramp of length ``transition`` (m), then a circular
    curve of radius ``radius`` (m) and cant ``cant_mm`` (mm) to the ``direction`` "left" or "right", with the
    irregularity of ``irregular`` (a :class:`~trackdamage.track.layout.StraightTrack`) on top.

    Parameters
    ----------
    irregular : StraightTrack
        The tangent track whose irregularity lies on the curve.
    radius : float
        Curve radius (m), > 0.
    cant_mm : float
        Cant of the circular curve (mm), >= 0.
    transition : float
        Transition length (m), >= 0 (0: the curvature and cant step at ``start``).
    direction : str
        "left" or "right".
    start : float
        Track position of the start of the transition (m).
    """

    def __init__(self, irregular: StraightTrack, radius: float, cant_mm: float, transition: float, direction: str,
                 start: float):
        if not (math.isfinite(radius) and radius > 0.0):
            raise InputError(f"curve radius must be > 0 m, got {radius!r}")
        if direction not in ("left", "right"):
            raise InputError(f"curve direction must be 'left' or 'right', got {direction!r}")
        sign = 1.0 if direction == "left" else -1.0
        self.irregular, self.radius, self.cant_mm = irregular, float(radius), float(cant_mm)
        self.transition, self.direction, self.start = float(transition), direction, float(start)
        self.kappa = sign / self.radius
        self.cant0 = sign * cant_angle(self.cant_mm)

    @property
    def curve_start(self) -> float:
        """Track position (m) where the circular curve begins (end of the transition)."""
        return self.start + self.transition

    def _ramp(self, s):
        s = np.asarray(s, dtype=float)
        if self.transition <= 0.0:
            return (s >= self.start).astype(float)
        return np.clip((s - self.start) / self.transition, 0.0, 1.0)

    def curvature(self, s):
        """Curvature (1/m, + left) at track positions ``s``.

        Parameters
        ----------
        s : array_like
            Track positions (m).
        """
        return self.kappa * self._ramp(s)

    def cant(self, s):
        """Cant angle (rad, + right rail raised) at track positions ``s``.

        Parameters
        ----------
        s : array_like
            Track positions (m).
        """
        return self.cant0 * self._ramp(s)

    def tables(self, length: float, ds: float) -> LayoutTables:
        """The irregularity's own grid and samples (as the straight track) with this curvature and cant on it.

        Parameters
        ----------
        length : float
            Track length to cover (m).
        ds : float
            Grid spacing (m), used by layouts that sample their functions (not by this one).
        """
        base = self.irregular.tables(length, ds)
        s = base.s0 + base.ds * np.arange(base.n)
        rows = dict(base.rows)
        rows["curvature"] = np.ascontiguousarray(self.curvature(s))
        rows["cant"] = np.ascontiguousarray(self.cant(s))
        return LayoutTables(base.s0, base.ds, rows)


def curved_track(config, length: float, dx: float, band_m, start: float = 0.0) -> CurvedTrack:
    """The built-in ``curve`` layout of a run: the run's ``curve_radius_m``, ``cant_mm``, ``transition_m`` (default
    :func:`default_transition_m`) and ``curve_direction``, the transition starting at track position ``start`` (m),
    with the straight layout's irregularity (:func:`trackdamage.track.layout.straight_track`).

    Parameters
    ----------
    config : RunConfig
        The run.
    length : float
        Track length to cover (m).
    dx : float
        Grid of the irregularity (m).
    band_m : sequence of float
        Wavelength band of the irregularity synthesis (m).
    start : float
        Track position of the start of the transition (m).
    """
    transition = config.transition_m if config.transition_m is not None else default_transition_m(config.cant_mm)
    return CurvedTrack(straight_track(config, length, dx, band_m), config.curve_radius_m, config.cant_mm, transition,
                       config.curve_direction, start)


register_layout("curve", curved_track)

__all__ = ["CANT_BASE", "CurvedTrack", "balance_speed", "cant_angle", "cant_deficiency_mm", "curved_track",
           "default_transition_m"]
