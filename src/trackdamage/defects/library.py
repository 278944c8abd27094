"""More built-in wheel defects, registered through :func:`~.registry.register_defect` like any user defect.

* ``eccentric`` (:class:`EccentricDefect`): a round wheel of radius R whose centre sits ``e_mm`` off the axle's axis.
  Out-of-roundness of the first order (one wavelength per revolution) in the survey of Nielsen & Johansson,
  "Out-of-round railway wheels - a literature survey", Proc. IMechE Part F 214 (2000) 79-91. The profile is the
  exact polar equation of the offset circle, not its first-order form e cos(φ − ψ).
* ``measured`` (:class:`MeasuredDefect`): a measured out-of-round profile Δr from a CSV file (:func:`read_profile_csv`),
  interpolated linearly and periodically in the wheel angle; e.g. the radial run-out records of Nielsen & Johansson
  (2000), Section 2.
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError
from .builtin import _finite
from .registry import register_defect

#: fewest distinct samples per revolution a measured profile must have
MIN_POINTS = 4
#: a last sample within this fraction of a revolution of first + one revolution closes the profile (and is dropped)
CLOSE_TOL = 1e-4
#: a closing sample must repeat the first value within this fraction of the profile's peak-to-peak (or 1e-9 m)
CLOSE_VALUE_TOL = 1e-3
#: abscissa headers (lower case, spaces and brackets removed) -> factor to radians ("m" = metres of arc on R)
ABSCISSA_HEADERS = {"angle_deg": "deg", "angle_rad": "rad", "position_m": "m", "position_mm": "mm"}
#: Δr headers -> factor to metres
DR_HEADERS = {"dr_mm": 1e-3, "dr_m": 1.0}


@dataclass(frozen=True)
class EccentricDefect:
    """An eccentric wheel: a circle of radius R about a centre offset by e from the axis (registered as ``eccentric``).

    The distance from the axis to the wheel's rim at wheel angle φ is exactly
    r(φ) = e cos(φ − ψ) + sqrt(R² − e² sin²(φ − ψ)), so Δr = r − R = e cos(φ − ψ) − e² sin²(φ − ψ)/(2R) + O(e⁴/R³),
    which is the first-order out-of-roundness (order 1) of Nielsen & Johansson (2000) and equals the ``polygon`` of
    order 1, amplitude e and phase −ψ to first order in e/R. The wheel-centre drop on a straight rail is exactly
    −e cos(φ − ψ) (the support function of a disc, Schneider 2014, Section 1.7).

    Parameters
    ----------
    e_mm : float
        Eccentricity e (mm, >= 0, < R): offset of the wheel's centre from the axle's axis.
    phase_deg : float
        ψ (degrees): the wheel angle of the largest radius R + e.
    wheel_radius : float
        Nominal wheel radius R (m), passed by the table builder.
    """

    e_mm: float
    phase_deg: float = 0.0
    wheel_radius: float = field(kw_only=True)

    def __post_init__(self) -> None:
        e = _finite("e_mm", self.e_mm, "eccentric")
        r = _finite("wheel_radius", self.wheel_radius, "eccentric")
        if r <= 0.0:
            raise InputError(f"defect 'eccentric': wheel_radius must be > 0 m, got {self.wheel_radius!r}")
        if e < 0.0 or e * 1e-3 >= r:
            raise InputError(f"defect 'eccentric': e_mm must be >= 0 and below the wheel radius "
                             f"({r * 1e3:.0f} mm), got {self.e_mm!r}")
        object.__setattr__(self, "e_mm", e)
        object.__setattr__(self, "wheel_radius", r)
        object.__setattr__(self, "phase_deg", _finite("phase_deg", self.phase_deg, "eccentric"))

    def radius_deviation(self, phi) -> np.ndarray:
        """Δr = e cos(φ − ψ) + sqrt(R² − e² sin²(φ − ψ)) − R (m) at wheel angles ``phi`` (rad).

        Parameters
        ----------
        phi : float or array_like
            Wheel angle [rad].

        Returns
        -------
        numpy.ndarray
            Δr [m].
        """
        a = np.asarray(phi, dtype=float) - math.radians(self.phase_deg)
        e, r = self.e_mm * 1e-3, self.wheel_radius
        s = e * np.sin(a)
        # sqrt(R² − s²) − R written as −s²/(R + sqrt(R² − s²)): no cancellation for e << R
        return e * np.cos(a) - s * s / (r + np.sqrt(r * r - s * s))


def _header_key(name: str) -> str:
    """'Angle [deg]', 'angle (deg)', ' ANGLE_DEG ' -> 'angle_deg'."""
    s = name.strip().lower().lstrip("\ufeff")
    s = re.sub(r"[\[\]()]", " ", s)
    return "_".join(s.split())


def read_profile_csv(path, wheel_radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Read a measured wheel out-of-roundness Δr from a CSV file: one revolution, sorted, closing sample dropped.

    File format: UTF-8 text, comma-separated, lines starting with ``#`` are comments; a header line names two columns
    (case-insensitive; ``[unit]`` or ``(unit)`` also accepted, e.g. ``angle [deg]``):

    * the abscissa, one of ``angle_deg`` (degrees), ``angle_rad`` (rad), ``position_m`` or ``position_mm``
      (circumferential position, arc length on the nominal radius R: φ = x/R);
    * Δr, ``dr_mm`` (mm) or ``dr_m`` (m), positive where the radius is larger than R, as measured (a constant offset
      is not removed: it lifts the wheel centre by that much).

    Further columns are ignored. The abscissa must be finite and strictly increasing, span at most one revolution
    and hold at least ``MIN_POINTS`` distinct samples of the revolution; the profile is taken as periodic. A last sample
    at first + one revolution (within ``CLOSE_TOL`` of a revolution) closes the profile: its Δr must repeat the first
    (within ``CLOSE_VALUE_TOL`` of the peak-to-peak, or 1e-9 m) and it is dropped; otherwise the open end (from the
    last sample round to the first) may be no wider than twice the widest step between samples.

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file.
    wheel_radius : float
        Nominal wheel radius R (m), to turn positions into angles.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Wheel angles (rad, strictly increasing, spanning less than 2π) and Δr (m) there.

    Raises
    ------
    InputError
        One line naming the file and the problem: missing, not UTF-8 text, empty, no known header, a bad or
        non-finite number, a non-increasing abscissa, more than one revolution, too few points, not closing.
    """
    where = f"defect profile file {str(path)!r}"
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{where} does not exist")
    try:
        raw = p.read_bytes()
        if b"\x00" in raw:
            raise InputError(f"{where} is binary, not a CSV text file")
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError(f"{where} is not UTF-8 text") from None
    except OSError as exc:
        raise InputError(f"cannot read {where}: {exc}") from None
    rows = [r for r in csv.reader(text.splitlines())
            if r and any(c.strip() for c in r) and not r[0].lstrip().lstrip("\ufeff").startswith("#")]
    if not rows:
        raise InputError(f"{where} is empty")
    keys = [_header_key(c) for c in rows[0]]
    xcol = next((i for i, k in enumerate(keys) if k in ABSCISSA_HEADERS), None)
    ycol = next((i for i, k in enumerate(keys) if k in DR_HEADERS), None)
    if xcol is None or ycol is None:
        raise InputError(f"{where} needs a header with one of {', '.join(ABSCISSA_HEADERS)} and one of "
                         f"{', '.join(DR_HEADERS)}; header was {rows[0]}")
    xs, ys = [], []
    for line, row in enumerate(rows[1:], start=2):
        vals = []
        for i in (xcol, ycol):
            cell = row[i].strip() if i < len(row) else "<missing>"
            try:
                v = float(cell)
            except ValueError:
                raise InputError(f"{where}, data row {line}: bad {keys[i]} value {cell!r}") from None
            if not math.isfinite(v):
                raise InputError(f"{where}, data row {line}: {keys[i]} is {cell!r} (not finite)")
            vals.append(v)
        xs.append(vals[0])
        ys.append(vals[1])
    unit = ABSCISSA_HEADERS[keys[xcol]]
    r = float(wheel_radius)
    to_rad = {"deg": math.pi / 180.0, "rad": 1.0, "m": 1.0 / r, "mm": 1e-3 / r}[unit]
    x = np.asarray(xs, dtype=float)
    dr = np.asarray(ys, dtype=float) * DR_HEADERS[keys[ycol]]
    if x.size < MIN_POINTS:
        raise InputError(f"{where} has {x.size} data row(s); a profile needs at least {MIN_POINTS}")
    bad = np.flatnonzero(np.diff(x) <= 0.0)
    if bad.size:
        j = int(bad[0])
        raise InputError(f"{where}: {keys[xcol]} is not strictly increasing ({x[j]!r} followed by {x[j + 1]!r})")
    rev = 2.0 * math.pi / to_rad  # one revolution in the file's unit
    span = float(x[-1] - x[0])
    if span > rev * (1.0 + CLOSE_TOL):
        raise InputError(f"{where}: {keys[xcol]} spans {span:g}, more than one revolution ({rev:g})")
    if span >= rev * (1.0 - CLOSE_TOL):
        tol = max(1e-9, CLOSE_VALUE_TOL * float(np.ptp(dr)))
        if abs(dr[-1] - dr[0]) > tol:
            raise InputError(f"{where}: the profile does not close: dr {dr[0]!r} m at {x[0]:g} and {dr[-1]!r} m one "
                             f"revolution later")
        x, dr = x[:-1], dr[:-1]
        if x.size < MIN_POINTS:
            raise InputError(f"{where} has {x.size} distinct sample(s) per revolution; a profile needs at least "
                             f"{MIN_POINTS}")
    else:
        gap, widest = rev - span, float(np.max(np.diff(x)))
        if gap > 2.0 * widest:
            raise InputError(f"{where}: {keys[xcol]} covers {span:g} of one revolution ({rev:g}); the open end "
                             f"{gap:g} is wider than twice the widest step {widest:g}")
    return x * to_rad, dr


@dataclass(frozen=True)
class MeasuredDefect:
    """A measured out-of-round wheel (registered as ``measured``): Δr read from a CSV file (:func:`read_profile_csv`),
    linearly interpolated, periodic in the wheel angle; the file's abscissa 0 is the wheel's reference φ = 0.

    The linear interpolant of samples of step h differs from a smooth profile by at most h² max|Δr''|/8 (e.g.
    A n² h²/8 for a polygon A cos nφ; Burden & Faires, *Numerical Analysis*, Thm. 3.3), and the wheel-centre drop,
    a maximum over the profile, differs by no more than Δr does.

    Parameters
    ----------
    path : str
        The CSV file (see :func:`read_profile_csv` for the accepted headers and units); a relative path is taken from
        the working directory. Read when the defect is made.
    scale : float
        Factor on the measured Δr (1, default: as measured; e.g. a campaign varies a worn profile's depth).
    wheel_radius : float
        Nominal wheel radius R (m), passed by the table builder (turns positions into angles).
    """

    path: str
    scale: float = 1.0
    wheel_radius: float = field(kw_only=True)
    angles: np.ndarray = field(init=False, repr=False, compare=False)
    dr: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.path, (str, Path)) or not str(self.path).strip():
            raise InputError(f"defect 'measured': path must be a file name, got {self.path!r}")
        r = _finite("wheel_radius", self.wheel_radius, "measured")
        if r <= 0.0:
            raise InputError(f"defect 'measured': wheel_radius must be > 0 m, got {self.wheel_radius!r}")
        object.__setattr__(self, "wheel_radius", r)
        object.__setattr__(self, "scale", _finite("scale", self.scale, "measured"))
        ang, dr = read_profile_csv(self.path, r)
        dr = dr * self.scale
        if r + float(dr.min()) <= 0.0:
            raise InputError(f"defect 'measured': {str(self.path)!r} removes the whole wheel radius "
                             f"(dr {float(dr.min())!r} m)")
        for name, arr in (("angles", ang), ("dr", dr)):
            arr = np.ascontiguousarray(arr, dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    def radius_deviation(self, phi) -> np.ndarray:
        """Δr (m) at wheel angles ``phi`` (rad): the periodic linear interpolant of the file's samples.

        Parameters
        ----------
        phi : float or array_like
            Wheel angle [rad].

        Returns
        -------
        numpy.ndarray
            Δr [m].
        """
        return np.interp(np.asarray(phi, dtype=float), self.angles, self.dr, period=2.0 * math.pi)


register_defect("eccentric", EccentricDefect)
register_defect("measured", MeasuredDefect)
