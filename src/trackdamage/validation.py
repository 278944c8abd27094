"""Small input checks shared by the library and the command line; each raises :class:`InputError` naming the value."""

from __future__ import annotations

import math
from pathlib import Path

from .errors import InputError


def finite(name: str, value: float) -> float:
    """Return ``value`` as float, or raise if it is not a finite number.

    Parameters
    ----------
    name : str
        Name of the value for the error message.
    value : float
        The value to check (any unit).

    Returns
    -------
    float
    """
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise InputError(f"{name} must be finite, got {value!r}")
    return x


def positive(name: str, value: float) -> float:
    """Return ``value`` as float, or raise if it is not finite and > 0.

    Parameters
    ----------
    name, value : str, float
        As in :func:`finite`.

    Returns
    -------
    float
    """
    x = finite(name, value)
    if x <= 0.0:
        raise InputError(f"{name} must be > 0, got {value!r}")
    return x


def non_negative(name: str, value: float) -> float:
    """Return ``value`` as float, or raise if it is not finite and >= 0.

    Parameters
    ----------
    name, value : str, float
        As in :func:`finite`.

    Returns
    -------
    float
    """
    x = finite(name, value)
    if x < 0.0:
        raise InputError(f"{name} must be >= 0, got {value!r}")
    return x


def read_text_file(path, what: str, strict: bool = True) -> str:
    """The text of a user's file; InputError naming ``what`` and the file if it cannot be read, is empty, is binary
    (holds NUL bytes) or, with ``strict``, is not UTF-8 (otherwise undecodable bytes become U+FFFD).

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    what : str
        What the file is, for the error message.
    strict : bool, optional
        Reject text that is not UTF-8.

    Returns
    -------
    str
    """
    p = Path(path)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise InputError(f"cannot read {what} {str(p)!r}: {exc.strerror or exc}") from None
    if not raw.strip():
        raise InputError(f"{what} {str(p)!r} is empty")
    if b"\x00" in raw:
        raise InputError(f"{what} {str(p)!r} is binary, not a text file")
    try:
        return raw.decode("utf-8", errors="strict" if strict else "replace")
    except UnicodeDecodeError as exc:
        raise InputError(f"{what} {str(p)!r} is not UTF-8 text (byte {exc.start})") from None
