"""Readers for measured wheel/rail profiles: two-column text, SIMPACK ``.prw``/``.prr``, MiniProf ``.ban``.

All readers return a :class:`~trackdamage.profiles.builtin.Profile` with ``frame="file"``: the points keep the
file's own axes and point order, only the length unit is converted to metres (mm assumed unless the file states
otherwise).  Use :func:`trackdamage.profiles.transform` to bring them into the package convention.  Malformed files
raise :class:`~trackdamage.errors.InputError` naming the file and line.

Formats (as found in the Manchester-benchmark files distributed with CONTACT, ``eve70a/CONTACT:examples``):

* two-column text: one ``y z`` pair per line (space, tab, comma or semicolon separated); blank lines and lines
  starting with ``#``, ``%``, ``!`` or ``//`` are comments.
* SIMPACK profile: ``header.begin``/``header.end`` with ``type = 0`` (rail) or ``1`` (wheel), ``spline.begin`` with
  processing keys (``units.len.f`` = length-unit factor l[user]/l[m]; ``mirror.y``, ``mirror.z``, ``inversion``,
  ``shift.y``, ``shift.z``, ``rotate`` are recorded in ``meta`` but not applied), then the points between
  ``point.begin`` and ``point.end``; ``!`` starts a comment (a commented-out point is skipped).
* MiniProf ``.ban``: ``Key=Value`` header lines (``XYPoints`` = point count, ``ColumnDef=X,Y``), then ``x y`` lines,
  in mm.  Some point lines carry a leading ``"`` marker; the point is kept and the count of marked points is
  recorded in ``meta["marked_points"]``.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..validation import read_text_file
from .builtin import Profile

__all__ = ["read_two_column", "read_simpack_profile", "read_miniprof_ban", "read_profile"]

_SPLIT = re.compile(r"[\s,;]+")
_UNITS = {"m": 1.0, "mm": 1e-3}


def _open_text(path) -> tuple[Path, list[str]]:
    p = Path(path)
    # undecodable bytes (a Latin-1 comment) become U+FFFD; a number that contains one is refused by its line
    return p, read_text_file(p, "profile file", strict=False).splitlines()


def _pair(p: Path, lineno: int, s: str) -> tuple[float, float]:
    parts = [t for t in _SPLIT.split(s.strip()) if t]
    if len(parts) < 2:
        raise InputError(f"{p.name}:{lineno}: expected two numbers 'y z', got {s.strip()!r}")
    try:
        y, z = float(parts[0]), float(parts[1])
    except ValueError:
        raise InputError(f"{p.name}:{lineno}: not a number pair: {s.strip()!r}") from None
    if not (np.isfinite(y) and np.isfinite(z)):
        raise InputError(f"{p.name}:{lineno}: non-finite coordinate in {s.strip()!r}")
    return y, z


def _kind(kind: str | None, p: Path) -> str:
    if kind is None:
        raise InputError(f"{p.name}: cannot tell whether this is a wheel or a rail profile; pass kind='wheel'|'rail'")
    if kind not in ("wheel", "rail"):
        raise InputError(f"profile kind must be 'wheel' or 'rail', got {kind!r}")
    return kind


def _finish(p: Path, kind: str, ys: list, zs: list, scale: float, meta: dict) -> Profile:
    if len(ys) < 2:
        raise InputError(f"{p.name}: fewer than two profile points")
    return Profile(p.stem, kind, np.array(ys) * scale, np.array(zs) * scale, frame="file", meta=meta)


def read_two_column(path, kind: str | None = None, unit: str = "mm") -> Profile:
    """Read a two-column ``y z`` text profile (``unit`` 'mm' or 'm'); see the module docstring.

    Parameters
    ----------
    path : str or os.PathLike
        The profile file.
    kind : str, optional
        ``"wheel"`` or ``"rail"``; default from the file.
    unit : str, optional
        Unit of the file's coordinates, ``"mm"`` or ``"m"``.

    Returns
    -------
    Profile
        Coordinates in m.
    """
    if unit not in _UNITS:
        raise InputError(f"unit must be 'mm' or 'm', got {unit!r}")
    p, lines = _open_text(path)
    kind = _kind(kind, p)
    ys, zs = [], []
    for i, line in enumerate(lines, 1):
        s = line.strip()
        if not s or s.startswith(("#", "%", "!", "//")):
            continue
        y, z = _pair(p, i, s)
        ys.append(y)
        zs.append(z)
    return _finish(p, kind, ys, zs, _UNITS[unit], {"format": "two-column", "unit": unit})


def read_simpack_profile(path, kind: str | None = None) -> Profile:
    """Read a SIMPACK wheel (``.prw``) or rail (``.prr``) profile; see the module docstring.

    Parameters
    ----------
    path : str or os.PathLike
        The ``.prw`` or ``.prr`` file.
    kind : str, optional
        ``"wheel"`` or ``"rail"``; default from the file.

    Returns
    -------
    Profile
        Coordinates in m.
    """
    p, lines = _open_text(path)
    meta: dict = {"format": "simpack"}
    ys, zs = [], []
    in_points = False
    seen_points = False
    block = ""
    for i, line in enumerate(lines, 1):
        s = line.split("!", 1)[0].strip()
        if not s:
            continue
        low = s.lower()
        if low.endswith(".begin") and low != "point.begin":
            block = low[: -len(".begin")]
            continue
        if low.endswith(".end") and low != "point.end":
            block = ""
            continue
        if low == "point.begin":
            in_points, seen_points = True, True
            continue
        if low == "point.end":
            in_points = False
            continue
        if in_points:
            y, z = _pair(p, i, s)
            ys.append(y)
            zs.append(z)
            continue
        if "=" in s:
            key, val = (t.strip() for t in s.split("=", 1))
            val = val.strip("'\"")
            meta[f"{block}.{key}" if block == "header" else key] = val
    if not seen_points:
        raise InputError(f"{p.name}: no 'point.begin' block; not a SIMPACK profile")
    file_kind = {"0": "rail", "1": "wheel"}.get(meta.get("header.type", "").strip())
    if kind is None:
        kind = file_kind
    elif file_kind is not None and kind != file_kind:
        raise InputError(f"{p.name}: header says this is a {file_kind} profile, not a {kind} profile")
    try:
        factor = float(meta.get("units.len.f", "1000"))
    except ValueError:
        raise InputError(f"{p.name}: units.len.f is not a number: {meta['units.len.f']!r}") from None
    if not np.isfinite(factor) or factor <= 0:
        raise InputError(f"{p.name}: units.len.f must be > 0, got {meta.get('units.len.f')!r}")
    return _finish(p, _kind(kind, p), ys, zs, 1.0 / factor, meta)


def read_miniprof_ban(path, kind: str | None = None) -> Profile:
    """Read a MiniProf ``.ban`` profile (mm); see the module docstring.

    Parameters
    ----------
    path : str or os.PathLike
        The ``.ban`` file (mm).
    kind : str, optional
        ``"wheel"`` or ``"rail"``; default from the file.

    Returns
    -------
    Profile
        Coordinates in m.
    """
    p, lines = _open_text(path)
    kind = _kind(kind, p)
    meta: dict = {"format": "miniprof"}
    ys, zs = [], []
    marked = 0
    in_data = False
    for i, line in enumerate(lines, 1):
        s = line.strip()
        if not s:
            if "ColumnDef" in meta:
                in_data = True
            continue
        if not in_data and "=" in s and not s.startswith('"'):
            key, val = (t.strip() for t in s.split("=", 1))
            meta[key] = val
            if key.lower() == "columndef":
                in_data = True
            continue
        if s.startswith('"'):
            marked += 1
            s = s[1:]
        y, z = _pair(p, i, s)
        ys.append(y)
        zs.append(z)
    meta["marked_points"] = marked
    n_decl = meta.get("XYPoints")
    if n_decl is not None:
        try:
            n_decl_i = int(n_decl)
        except ValueError:
            raise InputError(f"{p.name}: XYPoints is not an integer: {n_decl!r}") from None
        if n_decl_i != len(ys):
            raise InputError(f"{p.name}: header says XYPoints={n_decl_i} but {len(ys)} points were read")
    return _finish(p, _kind(kind, p), ys, zs, 1e-3, meta)


def read_profile(path, kind: str | None = None, unit: str = "mm") -> Profile:
    """Read a profile file, choosing the reader by extension (.prw/.prr SIMPACK, .ban MiniProf, else two-column).

    Parameters
    ----------
    path, kind, unit : str or os.PathLike, str, str
        As in :func:`read_two_column`; ``unit`` applies to a two-column file only.

    Returns
    -------
    Profile
        Coordinates in m.
    """
    ext = Path(path).suffix.lower()
    if ext == ".prw":
        return read_simpack_profile(path, kind or "wheel")
    if ext == ".prr":
        return read_simpack_profile(path, kind or "rail")
    if ext == ".ban":
        return read_miniprof_ban(path, kind)
    return read_two_column(path, kind, unit)
