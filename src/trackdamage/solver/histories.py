"""What the integrator returns: time histories, named, for the post-processing layer."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError


@dataclass
class Histories:
    """Time histories of one run (SI units).

    Parameters
    ----------
    t : ndarray, shape (n_out,)
        Decimated sample times (s).
    q : ndarray, shape (n_out, ndof)
        Generalised coordinates at ``t`` (m, rad).
    w : ndarray, shape (n_out, nw, len(outputs))
        Decimated wheel outputs (SI units; names in ``outputs``, declared by the model variant).
    outputs : tuple of str
        Names of the columns of ``w``.
    t_full : ndarray, shape (n_steps,)
        Time of every step (s).
    full : ndarray, shape (n_steps, nw, len(record))
        Wheel quantities recorded at every step.
    record : tuple of str
        Names of the columns of ``full``.
    """

    t: np.ndarray
    q: np.ndarray
    w: np.ndarray
    outputs: tuple[str, ...]
    t_full: np.ndarray
    full: np.ndarray
    record: tuple[str, ...]

    def output(self, name: str) -> np.ndarray:
        """Decimated wheel output ``name`` (one of ``outputs``), shape (n_out, nw), SI units.

        Parameters
        ----------
        name : str
            One of ``outputs``.

        Returns
        -------
        numpy.ndarray
        """
        return self.w[:, :, _column(name, self.outputs, "output")]

    def recorded(self, name: str) -> np.ndarray:
        """Per-step wheel quantity ``name`` (one of ``record``), shape (n_steps, nw), SI units.

        Parameters
        ----------
        name : str
            One of ``record``.

        Returns
        -------
        numpy.ndarray
        """
        return self.full[:, :, _column(name, self.record, "recorded quantity")]


def _column(name: str, names: tuple[str, ...], what: str) -> int:
    if name not in names:
        raise InputError(f"unknown {what} {name!r}: the histories hold {', '.join(names)}")
    return names.index(name)


__all__ = ["Histories"]
