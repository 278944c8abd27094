"""The run summary's schema: every key once, with its unit, description, definition and the models producing it.

:data:`SUMMARY_SCHEMA` is the single list the consumers read: the ``trackdamage simulate`` printout (units), the NetCDF
attribute ``summary_units`` (:mod:`trackdamage.postprocess.dataset`), the campaign table's ``units`` attributes
(:mod:`trackdamage.campaign.table`) and README's key list (:func:`summary_keys_markdown`, between the markers
``<!-- summary-keys:begin -->`` and ``<!-- summary-keys:end -->``).

A key flagged ``ci95`` has the companion ``<key>_ci95`` (same unit): the 95 % confidence half-width of the mean from
the run's own per-revolution statistics (:mod:`trackdamage.damage.statistics`; NaN when the record holds fewer than
4 batches). A key with ``per`` set ("wheel" or "wheelset") is a mapping of name -> value (``*_all``); the NetCDF
attributes and the campaign table hold only the scalar keys.

:class:`RunSummary` is the typed, read-only view of one summary; the run store and the campaign keep plain dicts
(:meth:`RunSummary.as_dict`).

Paper: Ye, Shi, Poveda-Reyes & Hecht, *Quantification of the influence of rolling stock failures on track
deterioration*, J. Zhejiang Univ. Sci. A (2021), cited below as "Ye et al. 2021".
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, Iterator, Mapping, Optional

from ..errors import InputError

BOTH = ("full", "vertical")
FULL = ("full",)
#: value kinds of a key
KINDS = ("float", "int", "str", "mapping")
#: suffix of the confidence half-width companions
CI95_SUFFIX = "_ci95"
#: README markers of the generated key list
README_BEGIN = "<!-- summary-keys:begin -->"
README_END = "<!-- summary-keys:end -->"


@dataclass(frozen=True)
class SummaryKey:
    """One summary key.

    Parameters
    ----------
    key : str
        Summary key.
    unit : str
        Unit as printed ("kN", "J/m", "1e-5 per axle passage", "1" dimensionless, "" a label).
    description : str
        One line: what the value is.
    definition : str
        The formula, standard or paper equation it implements.
    models : tuple of str
        Models producing the key ("full", "vertical").
    ci95 : bool
        Whether the summary also holds ``<key>_ci95`` (same unit).
    kind : str
        "float", "int", "str" or "mapping".
    per : str or None
        For a mapping: what it is keyed by ("wheel" or "wheelset").
    """

    key: str
    unit: str
    description: str
    definition: str
    models: tuple = BOTH
    ci95: bool = False
    kind: str = "float"
    per: Optional[str] = None

    def keys(self) -> tuple[str, ...]:
        """The summary keys this entry declares: the key and, if flagged, its ``_ci95`` companion."""
        return (self.key, self.key + CI95_SUFFIX) if self.ci95 else (self.key,)


def _k(key, unit, description, definition, models=BOTH, ci95=False, kind="float", per=None) -> SummaryKey:
    return SummaryKey(key, unit, description, definition, tuple(models), ci95, kind, per)


_REV = "mean over the complete wheel revolutions of the evaluation window of"
_EN14363 = ("EN 14363:2016, 7.6: the largest absolute 2 m sliding mean of the 20 Hz low-passed signal (4th-order "
            "Butterworth, zero phase)")

#: every summary key, in the engine's order
SUMMARY_SCHEMA: tuple[SummaryKey, ...] = (
    _k("model", "", "engine model of the run: full (engine II) or vertical (engine I)", "run input", kind="str"),
    _k("Q_kN", "kN", "peak vertical wheel force of the wheel with the flat, mean per revolution",
       f"Ye et al. 2021, Eq. 15: {_REV} the per-revolution maximum of Q (full model: vertical component of the total "
       "wheel-rail force, both contact zones; vertical model: the normal force)", ci95=True),
    _k("Q_healthy_kN", "kN", "the same for the other wheel of the same wheelset (healthy_wheel)",
       "Ye et al. 2021, Eq. 15, as Q_kN", ci95=True),
    _k("Q_static_kN", "kN", "mean vertical force of the wheel with the flat", f"{_REV} the per-revolution mean of Q",
       ci95=True),
    _k("T_s", "N^1.21", "simplified track settlement of Q (Q in N)",
       "Ye et al. 2021, Eq. 3: T_s = Q^1.21 ln N with N the vehicle's axle passes (4 for the Bo-Bo; the natural "
       "logarithm reproduces Table B1); _ci95 by first-order propagation of Q's (JCGM 100:2008, Eq. 10)", ci95=True),
    _k("T_cf", "N^3 per wheel revolution", "track component fatigue per wheel revolution",
       f"Ye et al. 2021, Eq. 4 (UIC/ORE): {_REV} (A_i^2 + Y_qst^2)^1.5, one load cycle per revolution at its peak A_i "
       "(N), with the wheel's Y_qst (0 in the vertical model); engine-2.1.0 summed over the record", ci95=True),
    _k("k_rotations", "1", "number of complete wheel revolutions evaluated",
       "complete revolutions of period 2 pi R / V in the evaluation window "
       "(trackdamage.damage.peaks.rotation_peaks)", kind="int"),
    _k("Y_kN", "kN", "peak absolute lateral force of the wheel on its rail, mean per revolution",
       f"{_REV} the per-revolution maximum of abs(Y), Y + toward the field side", models=FULL, ci95=True),
    _k("Y_mean_kN", "kN", "mean lateral force of the wheel on its rail", f"{_REV} the per-revolution mean of Y",
       models=FULL, ci95=True),
    _k("Y_over_Q", "1", "(Y/Q)_2m of the wheel with the flat",
       f"{_EN14363}, of abs(Y/Q) (0 where Q <= 1 N)", models=FULL),
    _k("Y_over_Q_peak", "1", "raw maximum of abs(Y/Q) of the wheel with the flat",
       "maximum over the per-step samples of the evaluation window", models=FULL),
    _k("Y_qst_kN", "kN", "quasi-static lateral force of the wheel with the flat",
       "EN 14363:2016 quasi-static value: 20 Hz low-pass, 50 % percentile; _ci95 from the per-revolution medians",
       models=FULL, ci95=True),
    _k("Tgamma_J_per_m", "J/m", "peak wear number of the wheel with the flat, mean per revolution",
       f"Ye et al. 2021, Eq. 5 in the style of Eq. 15: {_REV} the per-revolution maximum of Tgamma = "
       "abs(Fx xi + Fy eta + M phi) summed over the contact zones (vertical model: abs(Fx xi))", ci95=True),
    _k("Tgamma_mean_J_per_m", "J/m", "mean wear number (energy dissipated per metre rolled)",
       f"{_REV} the per-revolution mean of Tgamma", ci95=True),
    _k("R_cf", "1e-5 per axle passage", "rail RCF damage per axle passage, averaged along the rail",
       "Burstow damage function (Ye et al. 2021, Fig. 7, after Burstow 2003) of the Tgamma time history, "
       f"D(t) = D(Tgamma(t)); {_REV} the per-revolution mean of D (the paper does not state its aggregation; "
       "engine-2.1.0 summed the per-revolution maxima over the record)", ci95=True),
    _k("R_cf_peak", "1e-5 per axle passage", "RCF damage at the most damaged point of each revolution",
       f"Ye et al. 2021, Fig. 7: {_REV} the per-revolution maximum of D(Tgamma(t))", ci95=True),
    _k("Tgamma_nospin_J_per_m", "J/m", "Tgamma_J_per_m without the spin term",
       "Ye et al. 2021, Eq. 5 without M phi (the WLRM practice, Burstow 2003), as Tgamma_J_per_m", models=FULL,
       ci95=True),
    _k("Tgamma_nospin_mean_J_per_m", "J/m", "Tgamma_mean_J_per_m without the spin term",
       "as Tgamma_mean_J_per_m, Tgamma without M phi", models=FULL, ci95=True),
    _k("R_cf_nospin", "1e-5 per axle passage", "R_cf from Tgamma without the spin term",
       "Ye et al. 2021, Fig. 7, as R_cf", models=FULL, ci95=True),
    _k("sum_Y_2m_kN", "kN", "largest track-shift force of any wheelset",
       f"{_EN14363}, of Y_L - Y_R of each wheelset", models=FULL),
    _k("sum_Y_2m_limit_kN", "kN", "Prud'homme's limit of the track-shift force",
       "EN 14363:2016, 7.6 (Prud'homme 1970): 10 + P0/3, P0 the static axle load in kN", models=FULL),
    _k("sum_Y_2m_margin_kN", "kN", "limit minus the largest track-shift force", "sum_Y_2m_limit_kN - sum_Y_2m_kN",
       models=FULL),
    _k("sum_Y_2m_kN_all", "kN", "track-shift force of every wheelset", "as sum_Y_2m_kN, per wheelset", models=FULL,
       kind="mapping", per="wheelset"),
    _k("Y_over_Q_2m", "1", "largest (Y/Q)_2m of any wheel", f"{_EN14363}, of Y/Q (0 where Q <= 1 N)", models=FULL),
    _k("Y_over_Q_2m_limit", "1", "limit of (Y/Q)_2m", "EN 14363:2016, 7.6: 0.8 (straight track, curves R >= 250 m)",
       models=FULL),
    _k("Y_over_Q_2m_margin", "1", "limit minus the largest (Y/Q)_2m", "Y_over_Q_2m_limit - Y_over_Q_2m", models=FULL),
    _k("Y_over_Q_2m_wheel", "", "wheel with the largest (Y/Q)_2m", "argmax over the wheels", models=FULL, kind="str"),
    _k("gauge_widening_mm", "mm", "largest loaded gauge minus the nominal gauge of any wheelset (< 0: narrows only)",
       "EN 13848-1 gauge point, 14 mm below the running surface, from the rails' lateral and roll motion "
       "(decimated states of the evaluation window)", models=FULL),
    _k("gauge_widening_dynamic_mm", "mm", "largest loaded-gauge widening relative to the static equilibrium",
       "as gauge_widening_mm, minus the static equilibrium's gauge", models=FULL),
    _k("gauge_narrowing_dynamic_mm", "mm", "largest loaded-gauge narrowing relative to the static equilibrium",
       "as gauge_widening_dynamic_mm, narrowing positive", models=FULL),
    _k("wheel", "", "wheel with the flat (1R: right wheel of the leading wheelset)", "run input", kind="str"),
    _k("speed_kmh", "km/h", "forward speed", "run input"),
    _k("flat_length_mm", "mm", "wheel flat length L_f (0: healthy)", "run input (Ye et al. 2021, Eq. 1)"),
    _k("flat_shape", "", "flat shape: haversine or chord", "run input", kind="str"),
    _k("irregularity", "", "track irregularity: erri-low, erri-high, none or a CSV path", "run input (ERRI B176)",
       kind="str"),
    _k("seed", "", "seed of the irregularity synthesis", "run input", kind="int"),
    _k("dt_ms", "ms", "integration time step", "run input"),
    _k("distance_m", "m", "distance travelled, settling included", "run input"),
    _k("settling_m", "m", "settling distance before the evaluation window", "track parameter [run] settling_distance"),
    _k("static_wheel_load_kN", "kN", "static wheel load", "vehicle mass times g / number of wheels"),
    _k("axle_torque_kNm", "kN m", "torque on every axle (+ traction, - braking)",
       "run input, else the vehicle parameter [drive] torque"),
    _k("curve_radius_m", "m", "radius of the run's curve (0: tangent track)", "run input (trackdamage.track.curve)"),
    _k("cant_mm", "mm", "cant of the curve", "run input: height difference over 1500 mm (EN 13803)"),
    _k("cant_deficiency_mm", "mm", "cant deficiency (< 0: cant excess; 0 on tangent track)",
       "EN 13803: 1500 V^2 / (g R) - h"),
    _k("vehicle_mass_kg", "kg", "the vehicle's mass", "sum of its bodies (VehicleModel.mass)"),
    _k("window_start_m", "m", "travelled distance where the evaluation window opens",
       "the settling distance; on a curve once the whole vehicle has run 10 m into the circular curve"),
    _k("sim_s", "s", "simulated time", "number of steps times dt"),
    _k("wall_s", "s", "wall-clock time of the run", "measured"),
    _k("engine_version", "", "engine version label", "trackdamage.simulation.ENGINE_VERSION", kind="str"),
    _k("healthy_wheel", "", "the other wheel of the flat wheel's wheelset", "run layout", kind="str"),
    _k("Y_qst_kN_all", "kN", "quasi-static lateral force of every wheel", "as Y_qst_kN, per wheel", models=FULL,
       kind="mapping", per="wheel"),
    _k("Y_mean_kN_all", "kN", "mean lateral force of every wheel on its rail (+ toward the field side)",
       "mean of Y over the evaluation window (EN 14363 sign)", models=FULL, kind="mapping", per="wheel"),
    _k("transition", "kN or 1", "peaks before the steady window (a curve's transition; empty on tangent track)",
       "Y_over_Q_2m, sum_Y_2m_kN, Y_max_kN (largest |Y|), Q_max_kN over [settling, window_start)", models=FULL,
       kind="mapping", per="peak"),
)

#: key (and ``_ci95`` companion) -> its entry
_BY_KEY: dict[str, SummaryKey] = {k: e for e in SUMMARY_SCHEMA for k in e.keys()}


def entry(key: str) -> SummaryKey:
    """The schema entry declaring ``key`` (a ``_ci95`` companion gives its base key's entry).

    Parameters
    ----------
    key : str
        Summary key.

    Returns
    -------
    SummaryKey
    """
    try:
        return _BY_KEY[key]
    except KeyError:
        raise InputError(f"unknown summary key {key!r}") from None


def is_summary_key(key: str) -> bool:
    """Whether ``key`` is a summary key or a ``_ci95`` companion of one.

    Parameters
    ----------
    key : str
        A column or summary name.

    Returns
    -------
    bool
    """
    return key in _BY_KEY


def unit(key: str) -> str:
    """Unit of summary key ``key`` as printed ("" for a label); a ``_ci95`` companion has its key's unit.

    Parameters
    ----------
    key : str
        Summary key.

    Returns
    -------
    str
    """
    return entry(key).unit


def keys_for(model: str) -> list[str]:
    """Every summary key a run of ``model`` produces ("full" or "vertical"), companions included, in schema order.

    Parameters
    ----------
    model : str
        "full" or "vertical".

    Returns
    -------
    list of str
    """
    if model not in BOTH:
        raise InputError(f"model must be one of {', '.join(BOTH)}, got {model!r}")
    return [k for e in SUMMARY_SCHEMA if model in e.models for k in e.keys()]


_COLUMN_SUFFIXES = ("_ci95_within", "_sd", "_ci95")


def column_unit(name: str) -> Optional[str]:
    """Unit of a campaign-table column named after a summary key, or None if it is not one.

    The replicate companions ``<key>_sd``, ``<key>_ci95``, ``<key>_ci95_within`` (:mod:`trackdamage.campaign.table`)
    and the ``summary_<key>`` of a key that clashes with an input share the key's unit; a label ("") gives None.

    Parameters
    ----------
    name : str
        Column name.

    Returns
    -------
    str or None
    """
    candidates = [name] + [name[: -len(s)] for s in _COLUMN_SUFFIXES if name.endswith(s)]
    candidates += [c[len("summary_"):] for c in list(candidates) if c.startswith("summary_")]
    for c in candidates:
        if c in _BY_KEY:
            return _BY_KEY[c].unit or None
    return None


def _check_value(e: SummaryKey, key: str, v: Any) -> None:
    """InputError naming ``key`` unless ``v`` is of the entry's kind (a ``_ci95`` companion is a number)."""
    number = isinstance(v, (int, float)) and not isinstance(v, bool)
    if key != e.key or e.kind == "float":
        ok = number
    elif e.kind == "int":
        ok = isinstance(v, int) and not isinstance(v, bool)
    elif e.kind == "str":
        ok = isinstance(v, str)
    else:
        ok = isinstance(v, Mapping) and all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                            for x in v.values())
    if not ok:
        raise InputError(f"summary key {key!r} must be a {'number' if key != e.key else e.kind}, got {v!r}")


@dataclass(frozen=True)
class RunSummary:
    """A run summary checked against :data:`SUMMARY_SCHEMA`, read-only, with units.

    Build it with :meth:`from_dict`; iterate to get ``(key, value, unit)``; ``summary[key]`` gives a value and
    :meth:`as_dict` the plain dict again (what the run store keeps).

    Parameters
    ----------
    model : str
        "full" or "vertical".
    values : Mapping
        The summary values (read-only), in summary order.
    """

    model: str
    values: Mapping[str, Any]

    @classmethod
    def from_dict(cls, summary: Mapping[str, Any], strict: bool = True) -> "RunSummary":
        """Check a summary dict against the schema of its ``model``.

        Parameters
        ----------
        summary : Mapping
            Run summary with a ``model`` key.
        strict : bool
            Require every key of the model (default); False accepts a subset (never an unknown key).

        Returns
        -------
        RunSummary
        """
        model = summary.get("model")
        if model not in BOTH:
            raise InputError(f"summary 'model' must be one of {', '.join(BOTH)}, got {model!r}")
        expected = keys_for(model)
        for k, v in summary.items():
            if k not in _BY_KEY or model not in _BY_KEY[k].models:
                raise InputError(f"summary key {k!r} is not produced by the {model} model")
            _check_value(_BY_KEY[k], k, v)
        missing = [k for k in expected if k not in summary]
        if strict and missing:
            raise InputError(f"summary of the {model} model lacks {', '.join(missing)}")
        values = {k: (MappingProxyType(dict(v)) if isinstance(v, Mapping) else v) for k, v in summary.items()}
        return cls(model, MappingProxyType(values))

    def as_dict(self) -> dict:
        """The plain summary dict (a copy; mappings as dicts)."""
        return {k: (dict(v) if isinstance(v, Mapping) else v) for k, v in self.values.items()}

    def unit(self, key: str) -> str:
        """Unit of ``key`` as printed (:func:`unit`).

        Parameters
        ----------
        key : str
            As in :func:`unit`.

        Returns
        -------
        str
        """
        return unit(key)

    def entry(self, key: str) -> SummaryKey:
        """Schema entry of ``key`` (:func:`entry`).

        Parameters
        ----------
        key : str
            As in :func:`entry`.

        Returns
        -------
        SummaryKey
        """
        return entry(key)

    def __getitem__(self, key: str) -> Any:
        return self.values[key]

    def __contains__(self, key: object) -> bool:
        return key in self.values

    def __len__(self) -> int:
        return len(self.values)

    def __iter__(self) -> Iterator[tuple[str, Any, str]]:
        """``(key, value, unit)`` of every key, in summary order."""
        return ((k, v, unit(k)) for k, v in self.values.items())

    def get(self, key: str, default: Any = None) -> Any:
        """``summary[key]`` or ``default``.

        Parameters
        ----------
        key : str
            A summary key (e.g. ``"Q_max"``).
        default : object, optional
            Returned when ``key`` is absent.
        """
        return self.values.get(key, default)


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def summary_keys_markdown() -> str:
    """README's key list: a Markdown table of :data:`SUMMARY_SCHEMA` (key, unit, models, meaning, definition).

    Returns
    -------
    str
        The table, ending in a newline (what README holds between :data:`README_BEGIN` and :data:`README_END`).
    """
    lines = ["| key | unit | models | meaning | definition |", "|---|---|---|---|---|"]
    for e in SUMMARY_SCHEMA:
        key = f"`{e.key}`" + (f", `{e.key}{CI95_SUFFIX}`" if e.ci95 else "")
        if e.per:
            key += f" (per {e.per})"
        models = "both" if set(e.models) == set(BOTH) else ", ".join(e.models)
        lines.append(f"| {key} | {_cell(e.unit) or '-'} | {models} | {_cell(e.description)} | {_cell(e.definition)} |")
    return "\n".join(lines) + "\n"


def readme_block(text: str) -> str:
    """The text between README's summary-key markers (InputError if they are missing).

    Parameters
    ----------
    text : str
        README contents.

    Returns
    -------
    str
    """
    try:
        start = text.index(README_BEGIN) + len(README_BEGIN)
        end = text.index(README_END, start)
    except ValueError:
        raise InputError(f"README lacks the markers {README_BEGIN} ... {README_END}") from None
    return text[start:end].strip("\n") + "\n"


def readme_with_summary_keys(text: str) -> str:
    """``text`` (README) with the block between the summary-key markers replaced by :func:`summary_keys_markdown`.

    Parameters
    ----------
    text : str
        README contents holding :data:`README_BEGIN` and :data:`README_END`.

    Returns
    -------
    str
    """
    readme_block(text)  # InputError if the markers are missing
    start = text.index(README_BEGIN) + len(README_BEGIN)
    return text[:start] + "\n" + summary_keys_markdown() + text[text.index(README_END, start):]


__all__ = ["SummaryKey", "SUMMARY_SCHEMA", "RunSummary", "entry", "unit", "keys_for", "is_summary_key",
           "column_unit", "summary_keys_markdown", "readme_block", "readme_with_summary_keys", "README_BEGIN",
           "README_END", "CI95_SUFFIX"]
