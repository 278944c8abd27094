"""Unit conversions at the edges.

SI inside the code; kN, mm and km/h at the command line and in reports. These helpers are the only place where the
factors live, so that a reader can check them once.
"""

from __future__ import annotations

KMH = 1.0 / 3.6  #: 1 km/h in m/s
MM = 1.0e-3  #: 1 mm in m
KN = 1.0e3  #: 1 kN in N
MS = 1.0e-3  #: 1 ms in s


def kmh_to_ms(v_kmh: float) -> float:
    """Speed in km/h to m/s.

    Parameters
    ----------
    v_kmh : float
        Speed [km/h].

    Returns
    -------
    float
        Speed [m/s].
    """
    return v_kmh * KMH


def ms_to_kmh(v_ms: float) -> float:
    """Speed in m/s to km/h.

    Parameters
    ----------
    v_ms : float
        Speed [m/s].

    Returns
    -------
    float
        Speed [km/h].
    """
    return v_ms / KMH
