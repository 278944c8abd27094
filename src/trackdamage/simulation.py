"""The simulation engine: the Bo-Bo locomotive of Ye et al. (2021) on the moving track, with a wheel flat.

Two models share the bodies, parameter sets, irregularity and flat (``Simulation(config, model=...)``):

* ``model="full"`` (default, **engine II**): lateral and yaw DOFs of carbody, bogies and wheelsets, lateral DOF of
  motors, rails and sleepers and the roll of the rails (:func:`trackdamage.vehicle.build_bobo` and
  :func:`trackdamage.track.build_moving_track` with ``lateral=True``); wheel-rail contact from precomputed S1002/60E2
  contact tables over the lateral shift and the wheel-rail relative roll (tread and flange zones, two-point
  contact; :mod:`trackdamage.contact.tables`) with conservative Hertz normal contact per zone; longitudinal, lateral and spin creepages and FASTSIM (8 x 8 grid, called at the RK4 stages,
  the two midpoint stages sharing one call; track TOML ``full_fastsim_nx/ny``, ``full_creep_update``)
  (:mod:`trackdamage.solver.variants.full`); vertical and lateral ERRI B176 irregularities.
* ``model="vertical"`` (**engine I**): the vertical-longitudinal model (:mod:`trackdamage.solver.variants.vertical`).

One stated lateral convention: y is positive to the LEFT in the engine (ISO 8855 vehicle axes,
:mod:`trackdamage.solver.system`); the excitation module's lateral irregularities (positive to the right) are
negated when loaded.

``Simulation(config).run()`` returns a :class:`SimulationResult` with ``.dataset`` (xarray) and ``.summary``
(dict). ``run_summary(config)`` is the same as a plain, picklable function for campaign workers.

Run layout. The run starts at static equilibrium on a perfect track at t = 0; the irregularity is faded in over the
first half of the settling distance (track TOML ``[run] settling_distance``, 5 m by default), the flat becomes active
once the settling distance is travelled and its first impact (flat middle at the bottom) comes half a wheel
revolution (pi R) after that. Damage is evaluated on the records from the end of settling to the end of the run
(``distance_m`` travelled in total), over complete wheel rotations (period 2 pi R/V, k rotations).

Summary values (all on the evaluation window; the chosen wheel is ``config.wheel``; sampled at every time step).
Every damage value is **intensive**: a mean per wheel revolution (or per metre of rail), so it does not grow with
the record length; each carries ``<key>_ci95``, the 95 % confidence half-width of that mean from the run's own
statistics (batch means over revolutions, the batch length from the autocorrelation,
:mod:`trackdamage.damage.statistics`; NaN when the record holds fewer than 4 batches):

* ``Q_kN``: Eq. 15, the mean over revolutions of the wheel's per-revolution maximum vertical force Q (full model:
  the vertical component of the total wheel-rail force, both contact zones; vertical model: the normal force).
* ``Q_healthy_kN``: the same for the other wheel of the same wheelset; ``Q_static_kN``: mean Q of the chosen wheel.
* ``T_s``: :func:`trackdamage.damage.settlement.simplified_settlement` (Eq. 3) of Q (N) with N = 4 axle passes and
  the natural logarithm, the reading of Eq. 3 that reproduces Table B1 exactly; ``T_s_ci95`` by first-order
  propagation of Q's.
* ``T_cf``: :func:`trackdamage.damage.fatigue.component_fatigue` (Eq. 4) **per wheel revolution**: the mean over
  revolutions of (A_i^2 + Y_qst^2)^1.5, one load cycle per revolution at its peak A_i, with the wheel's ``Y_qst``
  (full model; 0 in the vertical model), N^3 per revolution (engine-2.1.0 summed over the record).
* ``Y_kN`` (full model): mean over revolutions of the per-revolution maximum of |Y|, Y = lateral force of the wheel
  on its rail (+ toward the field side); ``Y_mean_kN`` its mean; ``Y_qst_kN``: EN 14363 quasi-static value (20 Hz
  low-pass, 50 % percentile, :mod:`trackdamage.damage.quasistatic`; its ``_ci95`` from the per-revolution medians);
  ``Y_qst_kN_all`` every wheel's.
* ``Tgamma_J_per_m``: mean over revolutions of the per-revolution maximum of the wear number (Eq. 15-style), full
  model Eq. 5 Tgamma = |Fx xi + Fy eta + M phi| summed over the wheel's contact zones (vertical model: |Fx xi|);
  ``Tgamma_mean_J_per_m`` its mean (energy per metre rolled); ``Tgamma_nospin_...`` (full model) without spin.
* ``R_cf``: Burstow RCF damage (:func:`trackdamage.damage.rcf.burstow_rcf_damage`, Fig. 7) of the Tgamma time
  history, D(t) = D(Tgamma(t)), **per axle passage averaged along the rail** (the mean of D over the rail rolled
  over), in 1e-5 per axle passage; ``R_cf_peak``: the mean over revolutions of the worst point of each revolution
  (max D within it), the damage at the rail's most damaged point per revolution; ``R_cf_nospin`` (full model):
  ``R_cf`` from Tgamma without spin. (engine-2.1.0's R_cf summed the per-revolution maxima over the record and grew
  without bound with its length; the paper does not state its aggregation, docs/paper-pipeline.md.)

Running safety (full model; EN 14363:2016, 7.6, :mod:`trackdamage.safety`). These are maxima over the record,
extreme values, not means: they can only grow with the record length, which is what a safety check wants.

* ``sum_Y_2m_kN``: the largest track-shift force |Y_L - Y_R| of any wheelset (20 Hz low-pass, 2 m sliding mean),
  ``sum_Y_2m_limit_kN`` Prud'homme's 10 + P0/3 (P0 the static axle load, kN), ``sum_Y_2m_margin_kN`` the limit
  minus the value, ``sum_Y_2m_kN_all`` per wheelset;
* ``Y_over_Q_2m``: the largest 2 m sliding mean of the 20 Hz low-passed Y/Q of any wheel, ``..._limit`` 0.8,
  ``..._margin``, ``..._wheel``; ``Y_over_Q`` and ``Y_over_Q_peak`` the chosen wheel's (Y/Q)_2m and raw maximum;
* ``gauge_widening_mm``: the largest loaded gauge minus the nominal gauge of any wheelset at the EN 13848-1 gauge
  point, 14 mm below the running surface (rail lateral and roll motion; negative if the gauge only narrows), ``gauge_widening_dynamic_mm`` relative to the
  static equilibrium, ``gauge_narrowing_dynamic_mm`` the largest narrowing relative to it.
* ``k_rotations``, ``sim_s`` (simulated time), ``wall_s``, ``engine_version``, ``model`` and the inputs.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from .config import RunConfig
from .contact.nominal import (ContactParameters, contact_resonance_hz, hertz_tangent_stiffness,
                              nominal_contact_parameters)
from .errors import InputError
from .params import load_track, load_vehicle
from .solver.equilibrium import static_equilibrium
from .solver.histories import Histories
from .solver.integrate import integrate
from .solver.model import build_model, configure
from .solver.variants import RunSetup, WheelSpec, get_variant, variant_names
from .solver.variants.vertical import CREEP_TABLE_EPS_MAX, CREEP_TABLE_POINTS, creep_table
from .track import build_moving_track
from .track.layout import TrackLayout, get_layout
from .track.moving_track import rail_crown_offset
from .vehicle import build_bobo, unsprung_motor_fraction, vehicle_mass

ENGINE_VERSION = "engine-2.2.0"
#: built-in models: "full" = engine II (lateral dynamics, contact tables, full creep; default), "vertical" = engine I
MODELS = ("full", "vertical")

GRAVITY = 9.81
#: runaway penetration limit (m): 2 mm is ~9 MN of Hertz force, far beyond any physical wheel load here
MAX_PENETRATION = 2.0e-3
#: minimum number of time steps per period of the wheel-rail contact resonance
MIN_STEPS_PER_CONTACT_PERIOD = 10
#: irregularity grid spacing (m)
IRREGULARITY_DX = 0.05
#: wheelset flange back spacing (m): 1360 mm, EN 13715 / UIC 510-2 nominal (the contact tables' wheel placement)
FLANGE_BACK_SPACING = 1.360


@dataclass
class SimulationResult:
    """Output of :meth:`Simulation.run`: ``dataset`` (xarray.Dataset) and ``summary`` (dict)."""

    dataset: Any
    summary: dict
    histories: Histories

    def to_netcdf(self, path) -> str:
        """Write the dataset to NetCDF: NetCDF-4 via the h5netcdf engine; if its h5py backend is not installed,
        NetCDF-3 via scipy (same variables and attributes). Returns the engine used."""
        return write_netcdf(self.dataset, path)


def write_netcdf(ds, path) -> str:
    """Write ``ds`` to ``path`` with engine h5netcdf (NetCDF-4), falling back to scipy (NetCDF-3) if h5py is absent."""
    try:
        ds.to_netcdf(path, engine="h5netcdf")
        return "h5netcdf"
    except ImportError:
        ds.to_netcdf(path, engine="scipy")
        return "scipy"


def _drive_torques(vehicle: dict, axle_torque_kNm: float | None = None) -> dict:
    """Traction (> 0) or braking torque on each wheelset, reacted by its bogie: the run's ``axle_torque_kNm`` if
    given, else the vehicle parameter set's ``[drive] torque``."""
    T = vehicle["drive"]["torque"] if axle_torque_kNm is None else axle_torque_kNm * 1e3
    torques: dict = {}
    if T != 0.0:
        for i in range(4):
            torques[f"wheelset{i + 1}"] = T
            torques[f"wheelset{i + 1}:reaction"] = f"bogie{1 if i < 2 else 2}"
    return torques


class Simulation:
    """One run of the vehicle-track model for a :class:`~trackdamage.config.RunConfig`.

    Construction validates everything and builds the model (raises InputError before any integration, e.g. for a
    time step that cannot resolve the contact); :meth:`run` integrates and post-processes.

    Parameters
    ----------
    config : RunConfig
        The run.
    creep_mode : str
        "table" (default) or "direct": the vertical variant's creep law through FASTSIM's self-similar table or
        FASTSIM at every call.
    model : str, optional
        Model variant (:func:`trackdamage.solver.variants.variant_names`); default ``config.model``.
    max_steps, max_memory_gb : float, optional
        Preflight limits (:mod:`trackdamage.preflight`).
    layout : TrackLayout, optional
        The track layout (:mod:`trackdamage.track.layout`); default the straight track with the run's irregularity.
    """

    def __init__(self, config: RunConfig, creep_mode: str = "table", model: str | None = None,
                 max_steps: float | None = None, max_memory_gb: float | None = None,
                 layout: TrackLayout | None = None):
        from .preflight import check_run

        if not isinstance(config, RunConfig):
            raise InputError(f"config must be a RunConfig, got {type(config).__name__}")
        if model is None:  # the run's own choice (RunConfig.model) unless overridden here
            model = config.model
        if model not in variant_names():
            raise InputError(f"model must be one of {', '.join(variant_names())}, got {model!r}")
        self.variant = get_variant(model)
        # preflight (trackdamage.preflight): steps and the histories' memory against their limits, before anything
        # proportional to the distance (irregularity, histories) is allocated
        self.estimate = check_run(config if model == config.model else config.updated(model=model), max_steps,
                                  max_memory_gb)
        self.model_name = model
        if creep_mode not in ("table", "direct"):
            raise InputError(f"creep_mode must be 'table' or 'direct', got {creep_mode!r}")
        self.creep_mode = creep_mode
        self.config = cfg = config
        self.vehicle = pv = load_vehicle(cfg.vehicle)
        self.track = pt = load_track(cfg.track)
        self.speed = V = cfg.speed_kmh / 3.6
        if not (math.isfinite(V) and V > 0):
            raise InputError(f"speed must be > 0 km/h, got {cfg.speed_kmh!r}")
        self.dt = cfg.dt_ms * 1e-3
        R0 = pv["wheelset"]["wheel_radius"]
        self.wheel_radius = R0
        L = cfg.flat_length_mm * 1e-3
        if L > 0.25 * 2 * math.pi * R0:
            raise InputError(f"flat length {cfg.flat_length_mm:g} mm exceeds a quarter of the wheel circumference "
                             f"({0.5 * math.pi * R0 * 1e3:.0f} mm)")
        self.settling = pt["run"]["settling_distance"]
        eval_len = cfg.distance_m - self.settling
        if eval_len < 2 * math.pi * R0:
            raise InputError(f"distance {cfg.distance_m:g} m leaves {eval_len:.3g} m after the settling distance "
                             f"({self.settling:g} m): need at least one wheel revolution ({2 * math.pi * R0:.3g} m)")
        self._assemble()
        self._place_layout_and_defects(layout)

    # ------------------------------------------------------------------------------------------------------------
    def _assemble(self) -> None:
        """Vehicle and track bodies, the model of the variant, the nominal contact (and the dt check), the slots."""
        cfg, pv, pt, R0, variant = self.config, self.vehicle, self.track, self.wheel_radius, self.variant
        c = pt["contact"]
        self.contact_table = tab = None
        if variant.lateral:
            from .contact.tables import contact_table

            tab = contact_table(c["wheel_profile"], c["rail_profile"], float(c["inclination"]),
                                float(pv["wheelset"]["gauge"]), FLANGE_BACK_SPACING, float(R0),
                                float(c["young_modulus"]), float(c["poisson_ratio"]))
            self.contact_table = tab
        bodies, elements, wdefs = build_bobo(pv, lateral=variant.lateral)
        xw = [w.x for w in wdefs[::2]]
        self.wheelset_x = xw
        tb, te, rails = build_moving_track(pt, xw, lateral=variant.lateral,
                                           rail_crown_y=tab.y_crown if tab is not None else None)
        x_lead = max(xw)
        wheels = [WheelSpec(w.name, w.wheelset, rails[w.name], 1.0 if w.y > 0 else -1.0, w.y, x_lead - w.x)
                  for w in wdefs]
        torques = _drive_torques(pv, cfg.axle_torque_kNm)
        self.model = model = build_model(variant, bodies + tb, elements + te, wheels, GRAVITY, torques)
        self.wheel_index = model.wheel_names.index(cfg.wheel)
        cp = self._nominal_contact_and_dt_check()
        self.setup = RunSetup(speed=self.speed, wheel_radius=R0, contact=c, nominal=cp,
                              max_penetration=MAX_PENETRATION, contact_table=tab,
                              rail_crown=rail_crown_offset(pt) if variant.lateral else (0.0, 0.0),
                              creep_mode=self.creep_mode)
        configure(model, self.setup)

    def _nominal_contact_and_dt_check(self) -> ContactParameters:
        """Static wheel load, nominal contact and contact resonance; refuse a dt that cannot resolve the contact."""
        pv, pt, cfg = self.vehicle, self.track, self.config
        self.static_wheel_load = P0 = vehicle_mass(pv) * GRAVITY / 8.0
        self.contact = cp = nominal_contact_parameters(pt, self.wheel_radius, pv["wheelset"]["gauge"], P0)
        m_unsprung = 0.5 * (pv["wheelset"]["mass"] + unsprung_motor_fraction(pv) * pv["motor"]["mass"])
        self.contact_resonance = f_c = contact_resonance_hz(hertz_tangent_stiffness(cp.C_H, P0), m_unsprung,
                                                            pt["rail"]["mass"])
        steps = 1.0 / (f_c * self.dt)
        if steps < MIN_STEPS_PER_CONTACT_PERIOD:
            raise InputError(
                f"dt = {cfg.dt_ms:g} ms is too large to resolve the wheel-rail contact: its resonance at "
                f"{f_c:.0f} Hz gets only {steps:.1f} steps per period (need >= {MIN_STEPS_PER_CONTACT_PERIOD}, "
                f"i.e. dt <= {1e3 / (f_c * MIN_STEPS_PER_CONTACT_PERIOD):.3g} ms)")
        return cp

    def _place_layout_and_defects(self, layout: TrackLayout | None) -> None:
        """The track layout (leading wheelset at s_start, last wheelset 1 m into the track at t = 0; irregularity
        faded in over the first half of the settling distance) and the wheel defects (wheel-centre trajectories of
        :mod:`trackdamage.defects`, active once the settling distance is travelled, the defect's reference point
        at the bottom half a revolution after that)."""
        from .defects import WheelFlat

        cfg, V, R0, xw = self.config, self.speed, self.wheel_radius, self.wheelset_x
        s_start = (max(xw) - min(xw)) + 1.0
        length = s_start + cfg.distance_m + 2.0
        if layout is None:
            layout = get_layout("straight")(cfg, length, IRREGULARITY_DX, self.track["run"]["irregularity_band_m"])
        self.layout = layout
        self.irregularity = getattr(layout, "track_irregularity", None)
        tables = layout.tables(length, IRREGULARITY_DX)
        if tables.curves and not self.variant.lateral:
            raise InputError(f"the {self.variant.name} model is a tangent-track model: its layout must not curve "
                             "or cant (use the full model)")
        self.model.set_layout(tables.s0, tables.ds, tables.rows, s_start, 0.5 * self.settling / V)

        L = cfg.flat_length_mm * 1e-3
        self.flat = flat = WheelFlat(L, R0, cfg.flat_shape)
        self.first_impact_distance = self.settling + math.pi * R0
        defects = {}
        if L > 0:
            defects[self.wheel_index] = _FlatTable(float(flat.table_rolled[0]),
                                                   float(flat.table_rolled[1] - flat.table_rolled[0]),
                                                   flat.circumference, flat.table_drop)
        self.model.set_defects(defects, -self.first_impact_distance, self.settling)
        self.n_steps = int(round(cfg.distance_m / V / self.dt))

    # ------------------------------------------------------------------------------------------------------------
    def static_equilibrium(self) -> np.ndarray:
        """Static equilibrium configuration q (m, rad)."""
        return static_equilibrium(self.model)

    def initial_velocity(self, q0: np.ndarray) -> np.ndarray:
        """Initial rates: at rest in the moving frame but for the wheelset spin that rolls the centred tread radius
        r(0) without creep (spin DOF = rotation beyond V/R0, so its rate is V/r(0) - V/R0); r(0) = R0 without a
        contact table."""
        v0 = np.zeros_like(q0)
        if self.contact_table is None:
            return v0
        from .contact.tables import RADIUS

        r_c = self.contact_table.at(0, RADIUS, 0.0)
        for w in range(len(self.model.wheels)):
            v0[self.model.wheel_int(w, "SPIN")] = self.speed / r_c - self.speed / self.wheel_radius
        return v0

    def run(self, progress: Callable[[int, int], None] | None = None, pure_python: bool = False,
            perturbation: dict[str, float] | None = None) -> SimulationResult:
        """Integrate the run and evaluate it.

        Parameters
        ----------
        progress : callable, optional
            ``progress(done_steps, total_steps)`` between chunks.
        pure_python : bool
            Run the pure-Python twins of the kernel and the stepper (:mod:`trackdamage.solver.reference`).
        perturbation : dict, optional
            Initial displacements (m, rad) added to the static equilibrium, by DOF label (``"wheelset1.y": 0.003``),
            e.g. for stability (hunting) studies.
        """
        t0 = time.perf_counter()
        q0 = self.static_equilibrium()
        self.q_static = q0.copy()
        labels = self.model.dofmap.labels()
        for name, val in (perturbation or {}).items():
            if name not in labels:
                raise InputError(f"unknown DOF {name!r} in perturbation (e.g. 'wheelset1.y')")
            q0[labels.index(name)] += float(val)
        h = integrate(self.model, q0, self.initial_velocity(q0), self.n_steps, self.dt, self.config.output_every,
                      progress, pure_python=pure_python)
        wall = time.perf_counter() - t0
        if self.variant.lateral:
            summary = self._summary_full(h, wall)
            return SimulationResult(self._dataset_full(h, summary), summary, h)
        summary = self._summary(h, wall)
        return SimulationResult(self._dataset(h, summary), summary, h)

    def _summary_full(self, h, wall: float) -> dict:
        from .damage.peaks import rotation_period
        from .damage.quasistatic import low_pass, quasi_static_value, sliding_mean_max
        from .damage.statistics import mean_ci95, rotation_values

        V = self.speed
        period = rotation_period(self.wheel_radius, V)
        keep = h.t_full * V >= self.settling - 1e-9
        t = h.t_full[keep]
        w = self.wheel_index
        w_h = self._healthy_wheel_index()
        Qw = h.full[keep, w, 0]
        Yw = h.full[keep, w, 1]
        Y_qst = quasi_static_value(Yw, self.dt)
        out: dict = {"model": "full"}
        out.update(self._vertical_summary(t, Qw, h.full[keep, w_h, 0], period, Y_qst))
        _with_ci(out, "Y_kN", rotation_values(t, np.abs(Yw), period, "max") / 1e3)
        _with_ci(out, "Y_mean_kN", rotation_values(t, Yw, period, "mean") / 1e3)
        yq = np.abs(_y_over_q(Yw, Qw))
        out["Y_over_Q"] = sliding_mean_max(yq, self.dt * V, 2.0, self.dt)
        out["Y_over_Q_peak"] = float(np.max(yq))
        out["Y_qst_kN"] = Y_qst / 1e3
        # half-width of the quasi-static value from the per-revolution medians of the low-passed Y
        out["Y_qst_kN_ci95"] = mean_ci95(rotation_values(t, low_pass(Yw, self.dt), period, "median") / 1e3)[1]
        out.update(self._wear_rcf_summary(t, h.full[keep, w, 2], h.full[keep, w, 3], period))
        out.update(self._safety_summary(h, keep))
        out.update(self._common_summary(h, wall))
        out["healthy_wheel"] = self.model.wheel_names[w_h]
        out["Y_qst_kN_all"] = {nm: quasi_static_value(h.full[keep, i, 1], self.dt) / 1e3
                               for i, nm in enumerate(self.model.wheel_names)}
        return out

    def _healthy_wheel_index(self) -> int:
        """The other wheel of the chosen wheel's wheelset."""
        w = self.wheel_index
        return w + 1 if w % 2 == 0 else w - 1

    def _vertical_summary(self, t, Qw, Qh, period, Y_qst: float) -> dict:
        """Q (Eq. 15), T_s (Eq. 3) and T_cf (Eq. 4 per wheel revolution) with their 95 % half-widths, and the number
        of complete revolutions ``k_rotations``."""
        from .damage.fatigue import component_fatigue
        from .damage.settlement import SETTLEMENT_EXPONENT, simplified_settlement
        from .damage.statistics import rotation_values

        peaks = rotation_values(t, Qw, period, "max")
        out: dict = {}
        _with_ci(out, "Q_kN", peaks / 1e3)
        _with_ci(out, "Q_healthy_kN", rotation_values(t, Qh, period, "max") / 1e3)
        _with_ci(out, "Q_static_kN", rotation_values(t, Qw, period, "mean") / 1e3)
        Q = out["Q_kN"] * 1e3
        out["T_s"] = float(simplified_settlement(Q, 4, log_base=math.e))
        # T_s = Q^1.21 ln 4 is smooth in Q: first-order propagation of Q's half-width
        out["T_s_ci95"] = SETTLEMENT_EXPONENT * out["T_s"] / Q * out["Q_kN_ci95"] * 1e3
        _with_ci(out, "T_cf", np.array([component_fatigue([a], Y_qst) for a in peaks]))
        out["k_rotations"] = int(len(peaks))
        return out

    def _safety_summary(self, h, keep) -> dict:
        """Running safety on the evaluation window (EN 14363:2016, 7.6; module docstring): per wheelset the track
        shift force sum Y (20 Hz low-pass, 2 m sliding mean) against Prud'homme's limit 10 + P0/3 kN, per wheel
        (Y/Q)_2m against 0.8, and the largest loaded-gauge widening."""
        from .damage.quasistatic import sliding_mean_max
        from .safety import Y_OVER_Q_LIMIT, prudhomme_limit
        m, dt, ds = self.model, self.dt, self.dt * self.speed
        full = h.full[keep]
        nw = len(m.wheel_names)
        sum_y = []
        for i in range(0, nw, 2):  # wheel pairs of a wheelset: (L, R); + toward the field side of each wheel
            sum_y.append(sliding_mean_max(full[:, i, 1] - full[:, i + 1, 1], ds, 2.0, dt))
        yq = []
        for i in range(nw):
            yq.append(sliding_mean_max(_y_over_q(full[:, i, 1], full[:, i, 0]), ds, 2.0, dt))
        P0 = 2.0 * self.static_wheel_load
        sy_lim = prudhomme_limit(P0)
        gauge = self._gauge_change(h.q[h.t * self.speed >= self.settling - 1e-9])  # the stored (decimated) states
        g_static = self._gauge_change(self.q_static[None, :])
        return {
            "sum_Y_2m_kN": max(sum_y) / 1e3,
            "sum_Y_2m_limit_kN": sy_lim / 1e3,
            "sum_Y_2m_margin_kN": (sy_lim - max(sum_y)) / 1e3,
            "sum_Y_2m_kN_all": {f"wheelset{j + 1}": v / 1e3 for j, v in enumerate(sum_y)},
            "Y_over_Q_2m": max(yq),
            "Y_over_Q_2m_limit": Y_OVER_Q_LIMIT,
            "Y_over_Q_2m_margin": Y_OVER_Q_LIMIT - max(yq),
            "Y_over_Q_2m_wheel": m.wheel_names[int(np.argmax(yq))],
            "gauge_widening_mm": float(np.max(gauge)) * 1e3,
            "gauge_widening_dynamic_mm": float(np.max(gauge - g_static)) * 1e3,
            "gauge_narrowing_dynamic_mm": float(np.max(g_static - gauge)) * 1e3,
        }

    def _gauge_change(self, q: np.ndarray) -> np.ndarray:
        """Loaded-gauge change (m, + = wider) at the EN 13848-1 gauge point of every wheelset over the rows of
        ``q`` (:func:`trackdamage.solver.variants.full_diagnostics.dynamic_gauge_change`): shape (rows, wheelsets)."""
        from .solver.variants.full_diagnostics import dynamic_gauge_change

        return np.stack([dynamic_gauge_change(self.model, q, w) for w in range(0, len(self.model.wheel_names), 2)],
                        axis=1)

    @staticmethod
    def _wear_rcf_summary(t, tg, tgns, period) -> dict:
        """Tgamma and R_cf per wheel revolution with their 95 % half-widths (module docstring); the ``nospin`` keys
        from ``tgns`` unless it is None (the vertical model has no spin term)."""
        from .damage.rcf import burstow_rcf_damage
        from .damage.statistics import rotation_values

        d = np.asarray(burstow_rcf_damage(tg)) / 1e-5
        out: dict = {}
        _with_ci(out, "Tgamma_J_per_m", rotation_values(t, tg, period, "max"))
        _with_ci(out, "Tgamma_mean_J_per_m", rotation_values(t, tg, period, "mean"))
        _with_ci(out, "R_cf", rotation_values(t, d, period, "mean"))
        _with_ci(out, "R_cf_peak", rotation_values(t, d, period, "max"))
        if tgns is not None:
            dns = np.asarray(burstow_rcf_damage(tgns)) / 1e-5
            _with_ci(out, "Tgamma_nospin_J_per_m", rotation_values(t, tgns, period, "max"))
            _with_ci(out, "Tgamma_nospin_mean_J_per_m", rotation_values(t, tgns, period, "mean"))
            _with_ci(out, "R_cf_nospin", rotation_values(t, dns, period, "mean"))
        return out

    def _common_summary(self, h, wall: float) -> dict:
        cfg = self.config
        return {
            "wheel": cfg.wheel,
            "speed_kmh": float(cfg.speed_kmh),
            "flat_length_mm": float(cfg.flat_length_mm),
            "flat_shape": cfg.flat_shape,
            "irregularity": cfg.irregularity,
            "seed": int(cfg.seed),
            "dt_ms": float(cfg.dt_ms),
            "distance_m": float(cfg.distance_m),
            "settling_m": float(self.settling),
            "static_wheel_load_kN": self.static_wheel_load / 1e3,
            "axle_torque_kNm": float(self.vehicle["drive"]["torque"] if cfg.axle_torque_kNm is None
                                     else cfg.axle_torque_kNm * 1e3) / 1e3,
            "sim_s": float(self.n_steps * self.dt),
            "wall_s": float(wall),
            "engine_version": ENGINE_VERSION,
        }

    def _dataset_coords(self, h) -> tuple[list[str], dict]:
        """Units of the body DOFs and the Dataset coordinates (time, distance, wheel, dof) shared by both models."""
        m = self.model
        dm = m.dofmap
        units = ["rad" if d in ("roll", "pitch", "yaw", "spin") else "m" for _, d in dm.entries]
        coords = {
            "time": ("time", h.t, {"units": "s", "long_name": "time"}),
            "distance": ("time", h.t * self.speed, {"units": "m", "long_name": "distance travelled"}),
            "wheel": ("wheel", m.wheel_names, {"long_name": "wheel: wheelset number (1 leads) and side L/R"}),
            "dof": ("dof", dm.labels(), {"long_name": "body.DOF (see trackdamage.solver.system)"}),
        }
        return units, coords

    def _dataset_full(self, h, summary: dict):
        import xarray as xr

        units, coords = self._dataset_coords(h)

        def var(col, units_, name):
            return (("time", "wheel"), h.output(col), {"units": units_, "long_name": name})

        data = {
            "vertical_force": var("Q", "N", "vertical wheel-rail force Q (both contact zones)"),
            "normal_force": var("N", "N", "wheel-rail normal force (sum of the contact zones)"),
            "lateral_force": var("Y", "N", "lateral wheel force on the rail Y, + toward the field side"),
            "flange_normal_force": var("N_flange", "N", "normal force of the flange-zone contact"),
            "creep_force_x": var("Fx", "N", "longitudinal creep force on the wheel"),
            "creep_force_y": var("Fy", "N", "lateral creep force on the wheel (contact plane, + to the left)"),
            "creepage_x": var("xi", "1", "longitudinal creepage (tread contact)"),
            "creepage_y": var("eta", "1", "lateral creepage (tread contact, contact plane, + to the left)"),
            "spin": var("phi", "1/m", "spin creepage (tread contact)"),
            "tgamma": var("tgamma", "J/m", "wear number |Fx xi + Fy eta + Mz phi| (Eq. 5), summed over contacts"),
            "tgamma_without_spin": var("tgamma_nospin", "J/m", "wear number without the spin term"),
            "penetration": var("delta", "m", "tread vertical approach (> 0 in contact)"),
            "lateral_shift": var("shift", "m", "wheel lateral shift relative to its rail, + toward the field side"),
            "displacement": (("time", "dof"), h.q - self.q_static[None, :],
                             {"units": "m or rad (see dof_units)",
                              "long_name": "generalised displacement from static equilibrium"}),
            "dof_units": (("dof",), np.array(units)),
        }
        attrs = {k: v for k, v in summary.items() if isinstance(v, (int, float, str))}
        attrs["title"] = "trackdamage engine II run (full model)"
        return xr.Dataset(data, coords=coords, attrs=attrs)

    # ------------------------------------------------------------------------------------------------------------
    def _summary(self, h: Histories, wall: float) -> dict:
        from .damage.peaks import rotation_period

        V = self.speed
        period = rotation_period(self.wheel_radius, V)
        keep = h.t_full * V >= self.settling - 1e-9
        t = h.t_full[keep]
        w = self.wheel_index
        w_h = self._healthy_wheel_index()
        out: dict = {"model": "vertical"}
        out.update(self._vertical_summary(t, h.recorded("Q")[keep, w], h.recorded("Q")[keep, w_h], period, 0.0))
        out.update(self._wear_rcf_summary(t, h.recorded("tgamma")[keep, w], None, period))
        out["healthy_wheel"] = self.model.wheel_names[w_h]
        out.update(self._common_summary(h, wall))
        return out

    def _dataset(self, h: Histories, summary: dict):
        import xarray as xr

        units, coords = self._dataset_coords(h)
        tg = h.output("tgamma")
        data = {
            "normal_force": (("time", "wheel"), h.output("Q"), {"units": "N", "long_name": "wheel-rail normal force"}),
            "creep_force_x": (("time", "wheel"), h.output("Fx"),
                              {"units": "N", "long_name": "longitudinal creep force on the wheel"}),
            "creepage_x": (("time", "wheel"), h.output("xi"), {"units": "1", "long_name": "longitudinal creepage"}),
            "tgamma": (("time", "wheel"), tg, {"units": "J/m", "long_name": "wear number |Fx xi| (longitudinal)"}),
            "penetration": (("time", "wheel"), h.output("delta"),
                            {"units": "m", "long_name": "wheel-rail approach (> 0 in contact)"}),
            "displacement": (("time", "dof"), h.q - self.q_static[None, :],
                             {"units": "m or rad (see dof_units)",
                              "long_name": "generalised displacement from static equilibrium"}),
            "dof_units": (("dof",), np.array(units)),
        }
        attrs = {k: v for k, v in summary.items() if isinstance(v, (int, float, str))}
        attrs["title"] = "trackdamage engine I run (vertical model)"
        return xr.Dataset(data, coords=coords, attrs=attrs)


def _y_over_q(Y: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """Y/Q per sample, 0 where the wheel is unloaded (Q <= 1 N)."""
    return np.where(Q > 1.0, Y / np.maximum(Q, 1.0), 0.0)


def _with_ci(out: dict, key: str, per_revolution) -> None:
    """``out[key]`` = mean of the per-revolution values, ``out[key + "_ci95"]`` its 95 % half-width (batch means,
    :func:`trackdamage.damage.statistics.mean_ci95`; NaN when the record holds too few batches)."""
    from .damage.statistics import mean_ci95

    mean, half, _, _ = mean_ci95(np.asarray(per_revolution, dtype=float))
    out[key] = mean
    out[f"{key}_ci95"] = half


def run_summary(config: RunConfig, model: str | None = None) -> dict:
    """Run one configuration and return its summary dict (deterministic; importable in worker processes).
    ``model``: "full" (engine II) or "vertical" (engine I); default ``config.model``."""
    return Simulation(config, model=model).run().summary


__all__ = ["ENGINE_VERSION", "Simulation", "SimulationResult", "run_summary", "ContactParameters",
           "contact_resonance_hz", "hertz_tangent_stiffness", "creep_table", "nominal_contact_parameters"]


@dataclass(frozen=True)
class _FlatTable:
    x0: float
    ds: float
    period: float
    drop: np.ndarray
