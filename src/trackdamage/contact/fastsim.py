"""FASTSIM (Kalker 1982) tangential contact forces, and Kalker's linear theory.

Sign and axis conventions (the one statement for creepages and tangential forces; tested in test_fastsim.py)
-------------------------------------------------------------------------------------------------------------
* Contact frame: ``x`` in the rolling direction = direction of travel (material enters the patch at the
  **leading edge x = +a** and leaves at x = −a), ``y`` lateral in the tangent plane, ``z = x × y`` along the contact
  normal.  ``a`` is the semi-axis along x, ``b`` along y.
* Creepages (Kalker): ξ = (v_x,wheel − v_x,rail)/V, η = (v_y,wheel − v_y,rail)/V, where v are the velocities of the
  material points in contact and V the rolling speed; spin φ = (Ω_z,wheel − Ω_z,rail)/V [1/m].
* Forces ``Fx``, ``Fy`` and moment ``Mz`` (about z through the patch centre) are those **exerted by the rail on the
  wheel**.  They oppose the wheel's slip: for small creepages (Kalker's linear theory, c² = ab)

      Fx = −G c² C11 ξ,   Fy = −G c² C22 η − G c³ C23 φ,   Mz = G c³ C23 η − G c⁴ C33 φ.

  The force on the rail is the opposite.
* Frictional power per rolling distance (the wear number) Tγ = |Fx ξ + Fy η + Mz φ| [N = J/m]; the product
  Fx ξ + Fy η + Mz φ is ≤ 0 (energy is dissipated).

FASTSIM (J.J. Kalker, "A fast algorithm for the simplified theory of rolling contact", Vehicle System Dynamics 11
(1982) 1–13): flexibilities L1 = 8a/(3 C11 G), L2 = 8a/(3 C22 G), L3 = π a √(a/b)/(4 C23 G) (CONTACT ``simpflex``),
so that the small-creepage limit of Fx and Fy equals Kalker's linear theory.  The moment Mz does not: its full-adhesion
limit in the simplified theory is given in closed form by :func:`fastsim_linear_limit`.

Traction bound g = μ p3.  Default: the **elliptical** Hertz pressure p3 = 3N/(2πab) √(1 − x²/a² − y²/b²), as recommended
by CONTACT (user guide, "Flexibilities of the simplified theory"), because the total force then saturates at μN with
the true Hertzian distribution of local traction (which feeds local wear/RCF indices).  Option
``elliptic_bound=False``: Kalker's original parabolic p3 = 2N/(πab)(1 − x²/a² − y²/b²), which also saturates at μN
but permits up to 33 % higher local tractions near the centre.

Discretisation (cell-centred): ``ny`` strips of equal width 2b/ny at the strip centres y_j; each strip has ``nx``
cells of length dx = 2a(y_j)/nx, a(y) = a√(1 − y²/b²), with centres x_i = a(y_j) − (i + ½) dx.  The traction starts
at p = 0 on the leading edge and is marched from cell centre to cell centre (first step dx/2), using the rigid slip at
the middle of each step; the traction bound is applied at the cell centre; forces are Σ p_i dx dy (midpoint rule).
The full-adhesion tractions are then reproduced exactly at the centres, and the error of the forces falls as
O(1/n²) at small creepage (measured in tests/unit/test_fastsim.py), instead of the O(1/n) of a node-based scheme whose
last node sits on the trailing edge where the bound vanishes.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["fastsim", "fastsim_many", "fastsim_py", "fastsim_detail", "linear_kalker", "fastsim_linear_limit", "flexibilities",
           "DEFAULT_NX", "DEFAULT_NY"]

# Default grid 16 x 16.  Accuracy measured against independent references (tests/unit/test_fastsim.py) and a 200 x 200
# grid (benchmarks/contact.py), S1002/60E1 ellipse a/b = 0.6, N = 100 kN, μ = 0.35, elliptic bound:
#   pure longitudinal creepage vs the closed-form strip solution: 1.8 % at u = GabC11ξ/(μN) = 0.2, 0.5-0.7 % for u >= 1;
#   small creepage vs Kalker's linear theory: about 0.5 % on Fx, Fy and 2 % on Mz;
#   heavy spin (φ = 1 1/m, flange-like): forces within about 4 % (slip-boundary cells converge only as O(1/n)).
# Cost about 2.4 µs per call on the 2-core Xeon of the development machine when idle (0.4 s CPU per simulated
# second for 8 wheels at 20 000 steps/s).  12 x 12 costs 1.5 µs with about 1.5-2x these errors.
DEFAULT_NX = 16
DEFAULT_NY = 16


def flexibilities(a: float, b: float, G: float, C11: float, C22: float, C23: float) -> tuple[float, float, float]:
    """Kalker's FASTSIM flexibilities L1, L2, L3 [m³/N] (Kalker 1982; CONTACT m_hertz.f90 simpflex).

    Parameters
    ----------
    a, b : float
        Semi-axes of the contact ellipse, rolling and lateral [m].
    G : float
        Shear modulus [Pa].
    C11, C22, C23 : float
        Kalker's creep coefficients [1].

    Returns
    -------
    tuple of float
        L1, L2, L3 [m³/N] (= m/Pa).
    """
    return (8.0 * a / (3.0 * C11 * G), 8.0 * a / (3.0 * C22 * G), math.pi * a * math.sqrt(a / b) / (4.0 * C23 * G))


def linear_kalker(a: float, b: float, xi: float, eta: float, phi: float, G: float, C11: float, C22: float,
                  C23: float, C33: float = 0.0) -> tuple[float, float, float]:
    """Kalker's linear theory (Kalker 1967/1990): (Fx, Fy, Mz) on the wheel, conventions in the module docstring.

    Fx = −G ab C11 ξ;  Fy = −G ab C22 η − G (ab)^1.5 C23 φ;  Mz = G (ab)^1.5 C23 η − G (ab)² C33 φ.

    Parameters
    ----------
    a, b : float
        Semi-axes of the contact ellipse, rolling and lateral [m].
    xi, eta : float
        Longitudinal and lateral creepages [1].
    phi : float
        Spin creepage [1/m].
    G : float
        Shear modulus [Pa].
    C11, C22, C23 : float
        Kalker's creep coefficients [1].
    C33 : float, optional
        Kalker's spin-moment coefficient [1].

    Returns
    -------
    tuple of float
        Fx, Fy [N] and Mz [N m] on the wheel.
    """
    c2 = a * b
    c3 = c2 ** 1.5
    return (-G * c2 * C11 * xi, -G * c2 * C22 * eta - G * c3 * C23 * phi, G * c3 * C23 * eta - G * c2 * c2 * C33 * phi)


def fastsim_linear_limit(a: float, b: float, xi: float, eta: float, phi: float, G: float, C11: float, C22: float,
                         C23: float) -> tuple[float, float, float]:
    """Exact small-creepage (full adhesion) limit of the simplified theory with flexibilities L1, L2, L3.

    Integrating the adhesion tractions p_x = −(ξ/L1 − φy/L3)(a(y) − x), p_y = −(η/L2)(a(y) − x) − (φ/L3)(a(y)² − x²)/2
    (a(y) = a√(1 − y²/b²)) over the ellipse gives
    Fx = −(8a²b/3) ξ/L1,  Fy = −(8a²b/3) η/L2 − (πa³b/4) φ/L3,  Mz = (πa³b/4) η/L2 − (8/15) a²b³ φ/L3,
    which for Fx and Fy equals :func:`linear_kalker` by construction of L1, L2, L3.

    Parameters
    ----------
    a, b, xi, eta, phi, G, C11, C22, C23 : float
        As in :func:`linear_kalker` (units there).

    Returns
    -------
    tuple of float
        Fx, Fy [N] and Mz [N m] on the wheel.
    """
    L1, L2, L3 = flexibilities(a, b, G, C11, C22, C23)
    Fx = -(8.0 * a * a * b / 3.0) * xi / L1
    Fy = -(8.0 * a * a * b / 3.0) * eta / L2 - (math.pi * a**3 * b / 4.0) * phi / L3
    # Mz = ∫∫ (x p_y − y p_x) dA
    #  x p_y, η part:  −(η/L2) ∫ x (a(y) − x) dx = +(η/L2) 2a(y)³/3   -> ∫ dy: (η/L2)(2/3) a³ b (3π/8) = (η/L2) π a³ b/4
    #  x p_y, φ part:  −(φ/L3) ∫ x (a(y)² − x²)/2 dx = 0 (odd in x)
    #  −y p_x, φ part: −y·(φ y/L3)(a(y) − x) -> −(φ/L3) ∫ y² 2a(y)² dy = −(φ/L3) 2a² (4b³/15) = −(8/15)(φ/L3) a² b³
    #  −y p_x, ξ part: odd in y -> 0
    Mz = (math.pi * a**3 * b / 4.0) * eta / L2 - (8.0 / 15.0) * a * a * b**3 * phi / L3
    return Fx, Fy, Mz


@njit(cache=True)
def fastsim(a, b, N, xi, eta, phi, mu, G, C11, C22, C23, nx=DEFAULT_NX, ny=DEFAULT_NY, elliptic_bound=True):
    """FASTSIM creep forces (Fx, Fy, Mz) on the wheel [N, N, N·m]; compiled (numba), no input checks (hot path).

    Conventions and discretisation: module docstring.  Returns zeros when a, b or N are not positive.

    Parameters
    ----------
    a, b : float
        Semi-axes of the contact ellipse, rolling (x) and lateral (y) [m].
    N : float
        Normal load [N].
    xi, eta : float
        Longitudinal and lateral creepages [1].
    phi : float
        Spin creepage [1/m].
    mu : float
        Coefficient of friction [1].
    G : float
        Shear modulus [Pa].
    C11, C22, C23 : float
        Kalker's creep coefficients for a/b [1].
    nx, ny : int, optional
        Number of cells per strip and of strips of the grid [1].
    elliptic_bound : bool, optional
        True: traction bound from the elliptical Hertz pressure; False: Kalker's parabolic pressure (module
        docstring).

    Returns
    -------
    tuple of float
        Fx, Fy [N] and Mz [N m] on the wheel.
    """
    if not (a > 0.0 and b > 0.0 and N > 0.0):
        return 0.0, 0.0, 0.0
    L1 = 8.0 * a / (3.0 * C11 * G)
    L2 = 8.0 * a / (3.0 * C22 * G)
    L3 = math.pi * a * math.sqrt(a / b) / (4.0 * C23 * G)
    if elliptic_bound:
        pmax = mu * 3.0 * N / (2.0 * math.pi * a * b)
    else:
        pmax = mu * 2.0 * N / (math.pi * a * b)
    dy = 2.0 * b / ny
    Fx = 0.0
    Fy = 0.0
    Mz = 0.0
    # hoisted out of the cell loop: no division and, in adhesion, no square root per cell (the slip test compares
    # squares: |p^H| > g  <=>  |p^H|^2 > g^2 for g >= 0; the slip scale is then sqrt(g^2/|p^H|^2) = g/|p^H|)
    eta_L2 = eta / L2
    phi_L3 = phi / L3
    inv_a = 1.0 / a
    pmax2 = pmax * pmax
    for j in range(ny):
        y = -b + (j + 0.5) * dy
        ey = 1.0 - (y / b) * (y / b)
        ay = a * math.sqrt(ey)
        dx = 2.0 * ay / nx
        wx = xi / L1 - phi_L3 * y
        px = 0.0
        py = 0.0
        sx = 0.0
        sy = 0.0
        sm = 0.0
        for i in range(nx):
            xc = ay - (i + 0.5) * dx
            if i == 0:
                h = 0.5 * dx
                xm = ay - 0.25 * dx
            else:
                h = dx
                xm = ay - i * dx
            px = px - h * wx
            py = py - h * (eta_L2 + phi_L3 * xm)
            xa = xc * inv_a
            q = ey - xa * xa
            if elliptic_bound:
                g2 = pmax2 * q
            else:
                g2 = (pmax * q) * (pmax * q)
            hn2 = px * px + py * py
            if hn2 > g2:
                f = math.sqrt(g2 / hn2)
                px = px * f
                py = py * f
            sx += px
            sy += py
            sm += xc * py - y * px
        Fx += sx * dx * dy
        Fy += sy * dx * dy
        Mz += sm * dx * dy
    return Fx, Fy, Mz


@njit(cache=True)
def fastsim_many(a, b, N, xi, eta, phi, mu, G, C11, C22, C23, nx=DEFAULT_NX, ny=DEFAULT_NY, elliptic_bound=True):
    """:func:`fastsim` for arrays of contacts (e.g. the 8 wheels of a vehicle); all array arguments of equal length,
    ``G``, ``nx``, ``ny``, ``elliptic_bound`` scalars.  Returns three arrays (Fx, Fy, Mz).

    Parameters
    ----------
    a, b, N, xi, eta, phi, mu, C11, C22, C23 : numpy.ndarray
        One value per contact, each as in :func:`fastsim` (units there).
    G, nx, ny, elliptic_bound : float, int, int, bool
        As in :func:`fastsim`, shared by all contacts.

    Returns
    -------
    tuple of numpy.ndarray
        Fx, Fy [N] and Mz [N m] per contact.
    """
    n = a.shape[0]
    Fx = np.empty(n)
    Fy = np.empty(n)
    Mz = np.empty(n)
    for k in range(n):
        fx, fy, mz = fastsim(a[k], b[k], N[k], xi[k], eta[k], phi[k], mu[k], G, C11[k], C22[k], C23[k], nx, ny,
                             elliptic_bound)
        Fx[k] = fx
        Fy[k] = fy
        Mz[k] = mz
    return Fx, Fy, Mz


def fastsim_py(a, b, N, xi, eta, phi, mu, G, C11, C22, C23, nx=DEFAULT_NX, ny=DEFAULT_NY, elliptic_bound=True):
    """Pure-Python twin of :func:`fastsim` (same arithmetic, for tests and debugging).

    Parameters
    ----------
    a, b, N, xi, eta, phi, mu, G, C11, C22, C23, nx, ny, elliptic_bound : float, int, bool
        As in :func:`fastsim` (units there).

    Returns
    -------
    tuple of float
        Fx, Fy [N] and Mz [N m] on the wheel.
    """
    Fx, Fy, Mz, _ = _fastsim_python(a, b, N, xi, eta, phi, mu, G, C11, C22, C23, nx, ny, elliptic_bound, False)
    return Fx, Fy, Mz


def fastsim_detail(a, b, N, xi, eta, phi, mu, G, C11, C22, C23, nx=DEFAULT_NX, ny=DEFAULT_NY,
                   elliptic_bound=True) -> dict:
    """FASTSIM with per-element output (pure Python): forces, nodal tractions, slip flags, frictional dissipation.

    Returns a dict with ``Fx, Fy, Mz``; ``px, py`` (ny × nx cell-centre tractions [Pa], leading edge first), ``x``
    (ny × nx cell centres), ``y`` (strip centres), ``slip`` (ny × nx bool); ``dissipation`` [J/m]: the frictional work
    per unit rolling distance, Σ over cells of (mean traction of the marching step) · (slip displacement L·(p^H − p),
    L1 for x, L2 for y); ``trailing_energy`` [J/m]: elastic energy Σ L|p|²/2·dy released at the trailing edge;
    ``step_power`` [J/m]: Σ of (mean traction of the step) · (flexibility-weighted rigid slip
    (ξ − φ y L1/L3, η + φ x L2/L3)) · step length · dy.  The discrete energy balance
    step_power = −(dissipation + trailing_energy) holds to round-off for any L1, L2, L3; with equal flexibilities
    step_power → Fx ξ + Fy η + Mz φ as the grid is refined (in steady rolling Tgamma is the frictional power over V: Kalker, Three-dimensional Elastic Bodies in
    Rolling Contact, 1990).

    Parameters
    ----------
    a, b, N, xi, eta, phi, mu, G, C11, C22, C23, nx, ny, elliptic_bound : float, int, bool
        As in :func:`fastsim` (units there).
    """
    Fx, Fy, Mz, det = _fastsim_python(a, b, N, xi, eta, phi, mu, G, C11, C22, C23, nx, ny, elliptic_bound, True)
    det.update(Fx=Fx, Fy=Fy, Mz=Mz)
    return det


# twin of the compiled fastsim: kept in plain Python so that it can return the per-cell detail (fastsim_detail) and
# serve the tests as a reference for the compiled kernel, while the hot path carries no detail bookkeeping
def _fastsim_python(a, b, N, xi, eta, phi, mu, G, C11, C22, C23, nx, ny, elliptic_bound, detail):
    if not (a > 0.0 and b > 0.0 and N > 0.0):
        return 0.0, 0.0, 0.0, {}
    L1 = 8.0 * a / (3.0 * C11 * G)
    L2 = 8.0 * a / (3.0 * C22 * G)
    L3 = math.pi * a * math.sqrt(a / b) / (4.0 * C23 * G)
    if elliptic_bound:
        pmax = mu * 3.0 * N / (2.0 * math.pi * a * b)
    else:
        pmax = mu * 2.0 * N / (math.pi * a * b)
    dy = 2.0 * b / ny
    Fx = Fy = Mz = 0.0
    eta_L2 = eta / L2  # the same arithmetic as the compiled kernel (see there)
    phi_L3 = phi / L3
    inv_a = 1.0 / a
    pmax2 = pmax * pmax
    if detail:
        PX = np.zeros((ny, nx))
        PY = np.zeros((ny, nx))
        X = np.zeros((ny, nx))
        Y = np.zeros(ny)
        SL = np.zeros((ny, nx), dtype=bool)
        diss = trail = p_step = 0.0
    for j in range(ny):
        y = -b + (j + 0.5) * dy
        ey = 1.0 - (y / b) * (y / b)
        ay = a * math.sqrt(ey)
        dx = 2.0 * ay / nx
        wx = xi / L1 - phi_L3 * y
        px = py = 0.0
        sx = sy = sm = 0.0
        for i in range(nx):
            xc = ay - (i + 0.5) * dx
            if i == 0:
                h = 0.5 * dx
                xm = ay - 0.25 * dx
            else:
                h = dx
                xm = ay - i * dx
            px0, py0 = px, py
            px = px - h * wx
            py = py - h * (eta_L2 + phi_L3 * xm)
            xa = xc * inv_a
            q = ey - xa * xa
            if elliptic_bound:
                g2 = pmax2 * q
            else:
                g2 = (pmax * q) * (pmax * q)
            hn2 = px * px + py * py
            hx, hy = px, py
            if hn2 > g2:
                f = math.sqrt(g2 / hn2)
                px = px * f
                py = py * f
                if detail:
                    SL[j, i] = True
            if detail:
                # slip displacement of the cell L*(p^H - p); work = mean traction of the step . slip displacement
                diss += 0.5 * (L1 * (hx - px) * (px0 + px) + L2 * (hy - py) * (py0 + py)) * dy
                # power of the rigid slip over the step, in the same bookkeeping (step length h, mid-step slip)
                p_step += 0.5 * h * ((px0 + px) * (xi - phi * y * L1 / L3)
                                     + (py0 + py) * (eta + phi * xm * L2 / L3)) * dy
                PX[j, i] = px
                PY[j, i] = py
                X[j, i] = xc
            sx += px
            sy += py
            sm += xc * py - y * px
        if detail:
            Y[j] = y
            trail += 0.5 * (L1 * px * px + L2 * py * py) * dy
        Fx += sx * dx * dy
        Fy += sy * dx * dy
        Mz += sm * dx * dy
    det = {}
    if detail:
        det = {"px": PX, "py": PY, "x": X, "y": Y, "slip": SL, "dissipation": diss, "trailing_energy": trail,
               "step_power": p_step}
    return Fx, Fy, Mz, det
