"""Power spectral densities of track geometry irregularities, as pure functions of the spatial angular frequency.

Conventions (read once, used everywhere in :mod:`trackdamage.excitation`):

* ``omega`` is the spatial angular frequency Ω in **rad/m** (Ω = 2π/λ for wavelength λ in m).
* Every PSD is **one-sided and per rad/m**: the variance of the irregularity in a wavelength band is
  ``σ² = ∫ S(Ω) dΩ`` over the positive Ω of that band only (no factor 2, no negative frequencies).
  Vertical level, alignment and gauge spectra are in m²/(rad/m); the ERRI/German cross-level spectrum is an
  **angle** spectrum in rad²/(rad/m) (cross-level angle φ = Δh / (2b), b half the distance between the rail contact
  points), the FRA cross-level spectrum is a **height-difference** spectrum in m²/(rad/m).

Sources and what was checked:

* ERRI / ORE B176 (1989) "German" spectra: the functional forms and the constants Ωc = 0.8246, Ωr = 0.0206,
  Ωs = 0.4380 rad/m, b = 0.75 m and the low/high coefficients A_v, A_a, A_g below match several independent public
  implementations found with the search tool (a Python implementation of the German spectra with all four
  components; a MATLAB vehicle model with A_a = 2.119e-7 / A_v = 4.032e-7 for "low"; a track-quality script that
  overlays "ERRI low/high" lateral spectra with A_y = 2.119e-7 / 6.125e-7 and vertical A_z = 4.032e-7 / 1.08e-6 on
  measured PSDs, converting from per rad/m to per cycle/m with a factor 2π). A SIMPACK user forum post states that the
  predefined SIMPACK "ERRI B176" PSD is in m²/(rad/m). Hence: S per rad/m, and the **lateral (alignment) spectrum uses
  A_a**, not A_v.
* Uncertain and NOT verified against the B176 report itself: (1) whether B176 defines S as one-sided or two-sided.
  The public codes found integrate it as one-sided (variance = ∫₀^∞ S dΩ, amplitudes √(2 S ΔΩ)); a few use √(4 S ΔΩ)
  (i.e. treat it as two-sided), which gives RMS values larger by √2. We use one-sided. (2) The gauge and cross-level
  forms and A_g come from the German-spectrum literature (Chinese and German vehicle-dynamics texts), not from the
  B176 report; B176/SIMPACK practice for the paper's run is vertical + lateral only, most likely.
* FRA classes 1–6 (US Federal Railroad Administration, as used by Hamid & Yang and in the TTB-2D and STEM tools):
  A_v values checked in two public tools; A_a and Ωs are textbook values not re-checked ([M] in the notes). The
  formulas give cm²/(rad/m); we convert to m² with 1e-4. Treat the FRA option as secondary.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError

#: ERRI B176 / German spectra cut-off frequencies, rad/m (ORE B176 1989; German high-speed spectra).
OMEGA_C = 0.8246
OMEGA_R = 0.0206
OMEGA_S = 0.4380
#: Half the lateral distance between the rail contact points, m, used by the cross-level (angle) spectrum.
HALF_CONTACT_DISTANCE = 0.75


@dataclass(frozen=True)
class ErriCoefficients:
    """Roughness coefficients of the ERRI/German spectra, m²·rad/m."""

    vertical: float  #: A_v
    alignment: float  #: A_a
    gauge: float  #: A_g


#: "low" and "high" disturbance levels (ORE B176; German spectra).
ERRI_LEVELS: dict[str, ErriCoefficients] = {
    "low": ErriCoefficients(vertical=4.032e-7, alignment=2.119e-7, gauge=5.32e-8),
    "high": ErriCoefficients(vertical=1.080e-6, alignment=6.125e-7, gauge=1.032e-7),
}


def _omega(omega) -> np.ndarray:
    w = np.asarray(omega, dtype=float)
    if not np.all(np.isfinite(w)) or np.any(w < 0.0):
        raise InputError(f"spatial angular frequency omega must be finite and >= 0 rad/m, got {omega!r}")
    return w


def _level(level: str) -> ErriCoefficients:
    try:
        return ERRI_LEVELS[level]
    except (KeyError, TypeError):
        raise InputError(f"unknown ERRI disturbance level {level!r}; valid: {sorted(ERRI_LEVELS)}") from None


def erri_vertical_psd(omega, level: str = "low") -> np.ndarray:
    """Vertical level PSD S_v(Ω) = A_v Ωc² / ((Ω²+Ωr²)(Ω²+Ωc²)), one-sided, m²/(rad/m).

    Source: ORE/ERRI B176 (1989) "German" vertical spectrum; constants above.

    Parameters
    ----------
    omega : float or array_like
        Spatial angular frequency Ω [rad/m].
    level : str, optional
        Disturbance level, ``"low"`` or ``"high"``.

    Returns
    -------
    numpy.ndarray
        One-sided PSD [m²/(rad/m)].
    """
    w2 = _omega(omega) ** 2
    a = _level(level).vertical
    return a * OMEGA_C**2 / ((w2 + OMEGA_R**2) * (w2 + OMEGA_C**2))


def erri_alignment_psd(omega, level: str = "low") -> np.ndarray:
    """Lateral alignment PSD S_a(Ω) = A_a Ωc² / ((Ω²+Ωr²)(Ω²+Ωc²)), one-sided, m²/(rad/m).

    Source: ORE/ERRI B176 (1989) "German" lateral spectrum with A_a (see module docstring for the A_a vs A_v question).

    Parameters
    ----------
    omega, level : float or array_like, str
        As in :func:`erri_vertical_psd`.

    Returns
    -------
    numpy.ndarray
        One-sided PSD [m²/(rad/m)].
    """
    w2 = _omega(omega) ** 2
    a = _level(level).alignment
    return a * OMEGA_C**2 / ((w2 + OMEGA_R**2) * (w2 + OMEGA_C**2))


def erri_cross_level_psd(omega, level: str = "low") -> np.ndarray:
    """Cross-level ANGLE PSD S_c(Ω) = (A_v/b²) Ωc² Ω² / ((Ω²+Ωr²)(Ω²+Ωc²)(Ω²+Ωs²)), one-sided, rad²/(rad/m).

    The cross-level angle is φ = Δh/(2b) with Δh the height difference left minus right and b = 0.75 m; the height
    difference therefore has the PSD (2b)² S_c. Source: German spectra (ORE B176 family).

    Parameters
    ----------
    omega, level : float or array_like, str
        As in :func:`erri_vertical_psd`.

    Returns
    -------
    numpy.ndarray
        One-sided PSD [rad²/(rad/m)].
    """
    w2 = _omega(omega) ** 2
    a = _level(level).vertical
    return (a / HALF_CONTACT_DISTANCE**2) * OMEGA_C**2 * w2 / (
        (w2 + OMEGA_R**2) * (w2 + OMEGA_C**2) * (w2 + OMEGA_S**2)
    )


def erri_gauge_psd(omega, level: str = "low") -> np.ndarray:
    """Gauge deviation PSD S_g(Ω) = A_g Ωc² Ω² / ((Ω²+Ωr²)(Ω²+Ωc²)(Ω²+Ωs²)), one-sided, m²/(rad/m).

    Source: German spectra (ORE B176 family); A_g not checked against the B176 report.

    Parameters
    ----------
    omega, level : float or array_like, str
        As in :func:`erri_vertical_psd`.

    Returns
    -------
    numpy.ndarray
        One-sided PSD [m²/(rad/m)].
    """
    w2 = _omega(omega) ** 2
    a = _level(level).gauge
    return a * OMEGA_C**2 * w2 / ((w2 + OMEGA_R**2) * (w2 + OMEGA_C**2) * (w2 + OMEGA_S**2))


# --- FRA classes 1-6 -------------------------------------------------------------------------------------------

#: FRA scale factor k and cut-off Ωc (rad/m).
FRA_K = 0.25
FRA_OMEGA_C = 0.8245
#: A_v, A_a in cm²·rad/m and Ωs in rad/m per FRA class (1 worst .. 6 best).
FRA_CLASSES: dict[int, tuple[float, float, float]] = {
    1: (1.2107, 3.3634, 0.6046),
    2: (1.0181, 1.2107, 0.9308),
    3: (0.6816, 0.4128, 0.8520),
    4: (0.5376, 0.3027, 1.1312),
    5: (0.2095, 0.0762, 0.8209),
    6: (0.0339, 0.0339, 0.4380),
}
_CM2 = 1.0e-4  # cm² → m²


def _fra(track_class: int) -> tuple[float, float, float]:
    try:
        return FRA_CLASSES[int(track_class)]
    except (KeyError, TypeError, ValueError):
        raise InputError(f"unknown FRA track class {track_class!r}; valid: {sorted(FRA_CLASSES)}") from None


def fra_vertical_psd(omega, track_class: int) -> np.ndarray:
    """FRA vertical profile PSD S_v = k A_v Ωc² / (Ω²(Ω²+Ωc²)), one-sided, converted to m²/(rad/m).

    Source: FRA track classes as given by Hamid & Yang (1981) and used in TTB-2D/STEM. Diverges as Ω → 0: use a band.

    Parameters
    ----------
    omega : float or array_like
        Spatial angular frequency Ω [rad/m].
    track_class : int
        FRA track class, 1 to 6.

    Returns
    -------
    numpy.ndarray
        One-sided PSD [m²/(rad/m)].
    """
    w2 = _omega(omega) ** 2
    av, _, _ = _fra(track_class)
    with np.errstate(divide="ignore"):
        return _CM2 * FRA_K * av * FRA_OMEGA_C**2 / (w2 * (w2 + FRA_OMEGA_C**2))


def fra_alignment_psd(omega, track_class: int) -> np.ndarray:
    """FRA alignment PSD S_a = k A_a Ωc² / (Ω²(Ω²+Ωc²)), one-sided, m²/(rad/m). A_a values are [M] (unverified).

    Parameters
    ----------
    omega, track_class : float or array_like, int
        As in :func:`fra_vertical_psd`.

    Returns
    -------
    numpy.ndarray
        One-sided PSD [m²/(rad/m)].
    """
    w2 = _omega(omega) ** 2
    _, aa, _ = _fra(track_class)
    with np.errstate(divide="ignore"):
        return _CM2 * FRA_K * aa * FRA_OMEGA_C**2 / (w2 * (w2 + FRA_OMEGA_C**2))


def fra_cross_level_psd(omega, track_class: int) -> np.ndarray:
    """FRA cross-level (HEIGHT difference) PSD S_c = 4 k A_v Ωc² / ((Ω²+Ωc²)(Ω²+Ωs²)), one-sided, m²/(rad/m).

    Ωs values are [M] (unverified). The same form is used for gauge (:func:`fra_gauge_psd`).

    Parameters
    ----------
    omega, track_class : float or array_like, int
        As in :func:`fra_vertical_psd`.

    Returns
    -------
    numpy.ndarray
        One-sided PSD [m²/(rad/m)].
    """
    w2 = _omega(omega) ** 2
    av, _, ws = _fra(track_class)
    return _CM2 * 4.0 * FRA_K * av * FRA_OMEGA_C**2 / ((w2 + FRA_OMEGA_C**2) * (w2 + ws**2))


def fra_gauge_psd(omega, track_class: int) -> np.ndarray:
    """FRA gauge PSD, same form as the cross-level one (Hamid & Yang), one-sided, m²/(rad/m). [M].

    Parameters
    ----------
    omega, track_class : float or array_like, int
        As in :func:`fra_vertical_psd`.

    Returns
    -------
    numpy.ndarray
        One-sided PSD [m²/(rad/m)].
    """
    return fra_cross_level_psd(omega, track_class)


def wavelength_to_omega(wavelength_m: float) -> float:
    """Spatial angular frequency Ω = 2π/λ, rad/m.

    Parameters
    ----------
    wavelength_m : float
        Wavelength λ [m].

    Returns
    -------
    float
        Ω [rad/m].
    """
    return 2.0 * np.pi / float(wavelength_m)
