"""Wear number Tgamma (energy dissipated in the wheel-rail contact per distance rolled).

Reference: Ye, Shi, Poveda-Reyes & Hecht, J. Zhejiang Univ. Sci. A, Sec. 3.1.3, Eq. (5):
``Tgamma = Fx*vx + Fy*vy + M*phi``. The WLRM / VAMPIRE practice (Burstow 2003) leaves the spin term out; both are
provided, and the caller states which one feeds the RCF damage function (Burstow 2003).

Sign convention
---------------
``Fx, Fy, Mz`` are the creep forces and the spin moment exerted BY THE RAIL ON THE WHEEL, which oppose the
creepages ``xi`` (longitudinal), ``eta`` (lateral) and the spin ``phi`` (rad/m), as in Kalker's theory
(``Fx = -G a b C11 xi``; Kalker 1990, *Three-dimensional elastic bodies in rolling contact*). The wear number is the
dissipated energy per distance rolled and is therefore returned as a non-negative number:

    Tgamma = -(Fx*xi + Fy*eta + Mz*phi)  >= 0          [N = J/m]

For Kalker's linear theory the cross terms of C23 cancel, so this is ``G a b (C11 xi^2 + C22 eta^2 + a b C33 phi^2)``,
non-negative for every creepage. A clearly negative result means the forces were given in the opposite sign
convention (force on the rail, or along the creepage) and raises :class:`~trackdamage.errors.InputError`;
round-off below 1e-9 of the magnitude of the terms is set to 0.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ._checks import as_float_array, scalar_or_array

_ROUNDOFF = 1e-9


def _dissipation(terms, n_checked: int) -> np.ndarray:
    try:
        arrays = np.broadcast_arrays(*terms)
    except ValueError:
        raise InputError("force and creepage arguments must be scalars or arrays of matching shape") from None
    products = [arrays[i] * arrays[i + 1] for i in range(0, len(arrays), 2)]
    total = -np.sum(products, axis=0)
    checked = -np.sum(products[:n_checked], axis=0)
    scale = np.sum([np.abs(p) for p in products[:n_checked]], axis=0)
    wrong = checked < -_ROUNDOFF * scale
    if np.any(wrong):
        idx = tuple(int(i) for i in np.argwhere(np.atleast_1d(wrong))[0])
        raise InputError(
            "creep forces act along the creepage (dissipated energy per distance "
            f"{float(np.atleast_1d(checked)[idx]):.6g} N < 0 at index {idx[0] if len(idx) == 1 else idx}); "
            "pass the forces on the wheel, which oppose the creepages (Kalker convention), or negate them"
        )
    if n_checked == len(products):
        return np.maximum(total, 0.0)
    return total


def wear_number(Fx, xi, Fy=0.0, eta=0.0, Mz=0.0, phi=0.0):
    """Wear number ``Tgamma = -(Fx xi + Fy eta + Mz phi)`` including spin (paper Eq. (5)), N = J/m, >= 0.

    Parameters
    ----------
    Fx, Fy : float or array
        Longitudinal and lateral creep forces on the wheel, N (opposing the creepage, see module docstring).
    xi, eta : float or array
        Longitudinal and lateral creepages, dimensionless.
    Mz : float or array
        Spin creep moment on the wheel about the contact normal, N*m.
    phi : float or array
        Spin creepage, rad/m.

    Returns
    -------
    float or ndarray
        Tgamma in N (J/m), element-wise for arrays.
    """
    terms = [
        as_float_array("Fx (N)", Fx),
        as_float_array("xi (longitudinal creepage)", xi),
        as_float_array("Fy (N)", Fy),
        as_float_array("eta (lateral creepage)", eta),
        as_float_array("Mz (N*m)", Mz),
        as_float_array("phi (spin, rad/m)", phi),
    ]
    return scalar_or_array(_dissipation(terms, n_checked=3))


def wear_number_without_spin(Fx, xi, Fy=0.0, eta=0.0):
    """Wear number without the spin term, ``Tgamma = -(Fx xi + Fy eta)`` (WLRM/VAMPIRE practice, Burstow 2003), N.

    Same sign convention and units as :func:`wear_number`. Only the longitudinal term is checked for sign
    (``-Fx xi >= 0``): with spin, the lateral force carries the spin coupling (Kalker's C23) and ``-Fy eta`` may be
    negative, so this spin-free number can be < 0 when spin dominates; it is returned as computed (not clipped),
    and is then not a dissipated energy -- use :func:`wear_number` there.

    Parameters
    ----------
    Fx : float or array_like
        Longitudinal creep force on the wheel [N].
    xi : float or array_like
        Longitudinal creepage [1].
    Fy : float or array_like, optional
        Lateral creep force on the wheel [N].
    eta : float or array_like, optional
        Lateral creepage [1].

    Returns
    -------
    float or numpy.ndarray
        Tγ [N].
    """
    terms = [
        as_float_array("Fx (N)", Fx),
        as_float_array("xi (longitudinal creepage)", xi),
        as_float_array("Fy (N)", Fy),
        as_float_array("eta (lateral creepage)", eta),
    ]
    return scalar_or_array(_dissipation(terms, n_checked=1))
