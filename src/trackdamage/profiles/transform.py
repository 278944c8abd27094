"""Profile transformations: axis flips/shifts, rail inclination, and discrete surface curvature.

Conventions: :mod:`trackdamage.profiles`.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..validation import finite
from .builtin import Profile

__all__ = ["transform", "incline", "rotate_points", "surface_curvature"]


def transform(profile: Profile, mirror_y: bool = False, flip_z: bool = False, shift_y: float = 0.0,
              shift_z: float = 0.0) -> Profile:
    """Return a copy in the package frame: y -> -y if ``mirror_y``, z -> -z if ``flip_z``, then add the shifts [m].

    Points are re-ordered by increasing y when that makes them monotonic.

    Parameters
    ----------
    profile : Profile
        The profile (coordinates in m).
    mirror_y : bool, optional
        Negate y.
    flip_z : bool, optional
        Negate z.
    shift_y, shift_z : float, optional
        Shifts added to y and z [m].

    Returns
    -------
    Profile
    """
    y = np.array(profile.y)
    z = np.array(profile.z)
    if mirror_y:
        y = -y
    if flip_z:
        z = -z
    y = y + finite("shift_y", shift_y)
    z = z + finite("shift_z", shift_z)
    if y[0] > y[-1]:
        y, z = y[::-1], z[::-1]
    return Profile(profile.name, profile.kind, y, z, frame="trackdamage", meta=dict(profile.meta))


def rotate_points(y, z, angle: float):
    """Rotate points counter-clockwise in the (y, z) plane by ``angle`` [rad] about the origin.

    In the package frame (y toward the field side, z up) a positive angle tilts a rail's top toward the track
    centre, which is how rails are inclined.

    Parameters
    ----------
    y, z : array_like
        Point coordinates [m].
    angle : float
        Rotation angle [rad].

    Returns
    -------
    tuple of numpy.ndarray
        Rotated y, z [m].
    """
    c, s = math.cos(angle), math.sin(angle)
    y = np.asarray(y, dtype=float)
    z = np.asarray(z, dtype=float)
    return c * y - s * z, s * y + c * z


def incline(profile: Profile, inclination: float) -> Profile:
    """The rail ``profile`` inclined by ``inclination`` (tan of the angle, e.g. 1/40), top toward the track centre.

    The rotation is about the crown (origin).  Rail inclination is a track parameter (EN 13230/13674 practice:
    1:40 in central Europe, 1:20 in the UK and Sweden).

    Parameters
    ----------
    profile : Profile
        Upright rail profile (coordinates in m).
    inclination : float
        Inclination as a slope [1], |inclination| <= 0.2.

    Returns
    -------
    Profile
    """
    t = finite("inclination", inclination)
    if abs(t) > 0.2:
        raise InputError(f"inclination must be a slope such as 1/40 (|t| <= 0.2), got {inclination!r}")
    y, z = rotate_points(profile.y, profile.z, math.atan(t))
    return Profile(profile.name, profile.kind, y, z, frame=profile.frame,
                   meta={**profile.meta, "inclination": t})


def surface_curvature(y, z, convex_up: bool = True) -> np.ndarray:
    """Curvature of the sampled curve z(y) [1/m] by central differences on a non-uniform grid.

    ``kappa = ± z'' / (1 + z'^2)^1.5``; with ``convex_up=True`` (a rail) a head bulging upward is positive, with
    ``convex_up=False`` (a wheel, which bulges downward) a downward bulge is positive.  Differentiate sampled
    measured data only after smoothing; for built-ins use the analytic derivatives.

    Parameters
    ----------
    y, z : array_like
        Samples of the curve z(y) [m].
    convex_up : bool, optional
        True for a rail (upward bulge positive), False for a wheel.

    Returns
    -------
    numpy.ndarray
        Curvature [1/m].
    """
    y = np.asarray(y, dtype=float)
    z = np.asarray(z, dtype=float)
    d1 = np.gradient(z, y)
    d2 = np.gradient(d1, y)
    k = d2 / (1.0 + d1 * d1) ** 1.5
    return -k if convex_up else k
