"""Campaign configuration: the base run, the varied inputs, the design, the baseline and the surrogate (TOML).

A campaign is the whole technique route of Ye et al. (2021), Fig. 8 / Section 3.3: choose samples (Step 1), simulate
each (Steps 2-3), compute the deterioration (Step 4), the quantification indices (Step 5, Section 4.1) and a Kriging
surrogate per index (Step 6, Section 3.2). The TOML file looks like::

    replicates = 1              # top level, before the first [table]: runs per point (seeds base.seed + 0..N-1)

    [base]                      # any RunConfig field; the values every run shares
    distance_m = 25.0
    dt_ms = 0.05

    [vary]                      # the inputs that change from run to run
    speed_kmh = {min = 30, max = 90, step = 10}
    flat_length_mm = [0, 5, 10, 15, 20, 25, 30, 35, 40]

    [design]
    kind = "grid"               # grid | uniform | lhs | list | adaptive
    # n = 20, seed = 0          (uniform, lhs; initial design of adaptive)
    # points = [[30, 0], [90, 40]]   (list; in the order of [vary])

    [baseline]                  # the "normal train" of Eqs. (14)-(17); default: 30 km/h, no flat
    speed_kmh = 30
    flat_length_mm = 0

    [surrogate]
    indices = ["q_TS", "q_TCF", "q_AW", "q_RCF"]

Wheel defects. ``[[base.defects]]`` tables give the base run's defects (``kind``, ``wheel`` and the defect's
parameters, as :class:`~trackdamage.config.RunConfig` ``defects``). A defect parameter is an input under the key
``"defects.<i>.<param>"``: the parameter ``param`` of the base run's i-th defect (0-based, in file order), quoted in
TOML (unquoted dotted keys, i.e. nested tables ``defects.0.amplitude_mm = ...``, mean the same)::

    [[base.defects]]
    kind = "polygon"
    wheel = "2L"
    order = 20
    amplitude_mm = 0.05         # the value every run has unless [vary] changes it

    [vary]
    speed_kmh = {min = 30, max = 90}
    "defects.0.amplitude_mm" = {min = 0.0, max = 0.1}   # numeric: any design, a surrogate input

    [baseline]                  # required when [base] has defects: say what the normal train carries
    speed_kmh = 30
    flat_length_mm = 0
    "defects.0.amplitude_mm" = 0.0                      # or: defects = [] (no defect at all)

Such an input is numeric (range, or values that are all numbers) and then is a surrogate input like the fields. A
whole-number parameter (the polygon's ``order``) needs whole-number levels: give ``values`` or a grid ``step``, since
a uniform or LHS design picks real numbers in a range (the run then fails its defect check when planned). A
varied defect parameter must keep a number in the baseline (set it there, e.g. to 0, rather than ``defects = []``),
since the baseline is a point of the surrogate's table.

``replicates`` (default 1) runs every design point and the baseline N times with the irregularity seeds
``base.seed + r``, r = 0..N-1 (replicate 0 is the run a campaign without replicates makes, same run id), and the
table aggregates them (:func:`trackdamage.campaign.table.aggregate_replicates`).

Every key is checked: an unknown key or a bad value raises :class:`~trackdamage.errors.InputError` naming both.
"""

from __future__ import annotations

import math
import typing
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from ..config import InputModel, RunConfig, is_defect_key, read_toml, validated
from ..errors import InputError

RUN_FIELDS = tuple(RunConfig.model_fields)
def _is_numeric(annotation) -> bool:
    """float, int, or an optional one (``float | None``, e.g. axle_torque_kNm)."""
    if annotation in (float, int):
        return True
    args = typing.get_args(annotation)
    return bool(args) and type(None) in args and all(a in (float, int, type(None)) for a in args)


NUMERIC_FIELDS = tuple(name for name, f in RunConfig.model_fields.items() if _is_numeric(f.annotation))
INDEX_NAMES = ("q_TS", "q_TCF", "q_AW", "q_RCF")
DEFAULT_BASELINE = {"speed_kmh": 30.0, "flat_length_mm": 0.0}


class VarySpec(BaseModel):
    """One varied input: explicit ``values``, or a range ``min``..``max`` with ``step`` or ``levels`` (grid).

    A range without ``step`` or ``levels`` has 5 grid levels; uniform and LHS designs use only its bounds.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    values: tuple[Any, ...] | None = None
    min: float | None = None
    max: float | None = None
    step: float | None = Field(None, gt=0.0)
    levels: int | None = Field(None, ge=1)

    @model_validator(mode="after")
    def _complete(self) -> "VarySpec":
        if self.values is not None:
            if self.min is not None or self.max is not None or self.step is not None or self.levels is not None:
                raise ValueError("give either 'values' or a range 'min'/'max', not both")
            if len(self.values) == 0:
                raise ValueError("'values' is empty")
            return self
        if self.min is None or self.max is None:
            raise ValueError("a range needs both 'min' and 'max' (or give 'values')")
        for name in ("min", "max"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"'{name}' must be finite, got {getattr(self, name)!r}")
        if self.max < self.min:
            raise ValueError(f"'max' ({self.max}) is below 'min' ({self.min})")
        if self.step is not None and self.levels is not None:
            raise ValueError("give 'step' or 'levels', not both")
        return self

    @property
    def bounds(self) -> tuple[float, float]:
        """(low, high) of a numeric input."""
        if self.values is not None:
            nums = [float(v) for v in self.values]
            return min(nums), max(nums)
        return float(self.min), float(self.max)

    def n_levels(self) -> int:
        """How many levels :meth:`grid_levels` gives, counted without listing them."""
        if self.values is not None:
            return len(self.values)
        lo, hi = self.bounds
        if self.step is not None:
            return int(math.floor((hi - lo) / self.step + 1e-9)) + 1
        return self.levels if self.levels is not None else (1 if hi == lo else 5)

    def grid_levels(self) -> list[Any]:
        """The levels of this input in a full-factorial grid."""
        if self.values is not None:
            return list(self.values)
        lo, hi = self.bounds
        if self.step is not None:
            n = self.n_levels()
            return [_tidy(lo + i * self.step) for i in range(n)]
        n = self.levels if self.levels is not None else (1 if hi == lo else 5)
        if n == 1:
            return [_tidy(lo)]
        return [_tidy(lo + (hi - lo) * i / (n - 1)) for i in range(n)]


def _tidy(x: float) -> float:
    """Round away binary noise of ``lo + i*step`` (so 0.1*3 is 0.3 and run ids are stable)."""
    return float(round(x, 10))


class DesignSpec(BaseModel):
    """How the points are chosen (Ye et al., Section 3.3 Step 1)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    kind: Literal["grid", "uniform", "lhs", "list", "adaptive"] = "grid"
    n: int | None = Field(None, ge=1, description="number of points (uniform, lhs; initial points of adaptive)")
    seed: int = Field(0, ge=0, description="seed of a random design (lhs; uniform design search)")
    points: tuple[Any, ...] | None = Field(None, description="explicit points (kind = 'list')")
    # adaptive
    initial: Literal["uniform", "lhs", "grid-corners"] = Field("uniform", description="initial design of 'adaptive'")
    budget: int | None = Field(None, ge=2, description="maximum number of runs of 'adaptive'")
    target_nrmse: float = Field(
        0.02, gt=0.0, description="stop 'adaptive' when every index's LOO RMSE / range is below this"
    )
    batch: int = Field(0, ge=0, description="runs added per adaptive step (0: the number of workers)")
    criterion: Literal["mse", "loo"] = Field("mse", description="where to add runs: largest Kriging MSE or LOO error")

    @model_validator(mode="after")
    def _complete(self) -> "DesignSpec":
        if self.kind == "list" and not self.points:
            raise ValueError("design kind 'list' needs 'points'")
        if self.kind in ("uniform", "lhs") and self.n is None:
            raise ValueError(f"design kind {self.kind!r} needs 'n'")
        return self


class SurrogateSpec(BaseModel):
    """One Kriging surrogate per index (Ye et al., Section 3.2, Eqs. 6-13)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    enabled: bool = True
    indices: tuple[str, ...] = INDEX_NAMES
    inputs: tuple[str, ...] | None = Field(None, description="inputs of the surrogate (default: the numeric varied ones)")
    modes: tuple[Literal["dace", "ml"], ...] = Field(
        ("dace", "ml"), min_length=1, description="how theta is found (as `trackdamage paper`); maps use dace if listed"
    )
    figures: bool = Field(True, description="draw the Fig. 10/11 maps (PNG)")
    map_points: int = Field(41, ge=3, le=401, description="points per axis of the Fig. 10/11 maps")
    options: dict[str, Any] = Field(default_factory=dict, description="keyword arguments of surrogate.Kriging")

    @field_validator("options")
    @classmethod
    def _no_mode(cls, v: dict[str, Any]) -> dict[str, Any]:
        if "mode" in v:
            raise ValueError("give the Kriging mode as surrogate.modes, not in surrogate.options")
        return v

    @field_validator("indices")
    @classmethod
    def _known(cls, v: tuple[str, ...]) -> tuple[str, ...]:
        for name in v:
            if name not in INDEX_NAMES:
                raise ValueError(f"unknown index {name!r}: use {', '.join(INDEX_NAMES)}")
        return v


class CampaignConfig(InputModel):
    """A whole campaign; see the module docstring for the TOML layout."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str = "campaign"
    base: dict[str, Any] = Field(default_factory=dict)
    vary: dict[str, VarySpec]
    design: DesignSpec = DesignSpec()
    baseline: dict[str, Any] = Field(default_factory=lambda: dict(DEFAULT_BASELINE))
    surrogate: SurrogateSpec = SurrogateSpec()
    replicates: int = Field(1, ge=1, description="runs per design point (and baseline), seeds base.seed + 0..N-1")

    @field_validator("vary", mode="before")
    @classmethod
    def _shorthand(cls, v: Any) -> Any:
        if not isinstance(v, dict):
            return v
        out = {}
        for key, spec in _flatten_defect_keys(v).items():
            out[key] = {"values": list(spec)} if isinstance(spec, (list, tuple)) else spec
        return out

    @field_validator("baseline", mode="before")
    @classmethod
    def _baseline_keys(cls, v: Any) -> Any:
        return _flatten_defect_keys(v) if isinstance(v, dict) else v

    @model_validator(mode="after")
    def _check(self) -> "CampaignConfig":
        if not self.vary:
            raise ValueError("[vary] is empty: name at least one input to vary")
        for key in self.base:
            if is_defect_key(key):
                raise ValueError(f"base: {key!r}: give the base run's defects as [[base.defects]] tables")
        for key in list(self.base) + list(self.vary) + list(self.baseline):
            if key not in RUN_FIELDS and not is_defect_key(key):
                raise ValueError(f"unknown run parameter {key!r}: use one of {', '.join(RUN_FIELDS)} "
                                 "or 'defects.<i>.<parameter>'")
        for key in self.vary:
            if key in self.base:
                raise ValueError(f"{key!r} is both in [base] and in [vary]")
        if self.replicates > 1 and "seed" in self.vary:
            raise ValueError(
                f"replicates = {self.replicates} needs the seed free (replicates use seeds base.seed + 0..N-1), "
                "but 'seed' is a varied input: remove it from [vary] or set replicates = 1"
            )
        if self.replicates > 1 and "seed" in self.baseline:
            raise ValueError(f"replicates = {self.replicates}: the baseline cannot fix 'seed'")
        # every varied value and the baseline must make a valid run
        base = self.base_run()
        for key, spec in self.vary.items():
            if self.design.kind in ("uniform", "lhs", "adaptive") and not self.is_numeric(key):
                raise ValueError(f"design {self.design.kind!r} needs numeric inputs; {key!r} is not")
            if spec.values is None and key not in NUMERIC_FIELDS and not is_defect_key(key):
                raise ValueError(f"{key!r} is not numeric: give 'values', not a range")
            for value in spec.grid_levels() if spec.values is not None else spec.bounds:
                try:
                    base.updated(**{key: value})
                except InputError as exc:
                    raise ValueError(f"vary.{key} = {value!r}: {exc}") from None
        if base.defects and not any(k == "defects" or is_defect_key(k) for k in self.baseline):
            raise ValueError(
                f"[base] has {len(base.defects)} defect(s): say in [baseline] what the normal train carries, e.g. "
                '"defects.0.<parameter>" = 0 or defects = [] (none)'
            )
        try:
            bl = base.updated(**self.baseline)
        except InputError as exc:
            raise ValueError(f"baseline: {exc}") from None
        for key in self.vary:
            if is_defect_key(key) and self.is_numeric(key) and not _is_number(bl.value_of(key)):
                raise ValueError(f"baseline has no number for the varied input {key!r} (got {bl.value_of(key)!r}): "
                                 f'set "{key}" in [baseline]')
        if self.surrogate.inputs is not None:
            for key in self.surrogate.inputs:
                if key not in self.vary or not self.is_numeric(key):
                    raise ValueError(f"surrogate input {key!r} is not a numeric varied input")
        return self

    def is_numeric(self, key: str) -> bool:
        """Whether a varied input is numeric: a numeric RunConfig field, or a defect parameter
        ``defects.<i>.<param>`` given as a range or as values that are all numbers.

        Parameters
        ----------
        key : str
            The input's key in [vary].
        """
        if key in NUMERIC_FIELDS:
            return True
        spec = self.vary.get(key)
        if not is_defect_key(key) or spec is None:
            return False
        return spec.values is None or all(_is_number(v) for v in spec.values)

    # ---------------------------------------------------------------------------------------------------------
    def base_run(self) -> RunConfig:
        """The run every point starts from (RunConfig defaults updated by [base])."""
        try:
            return RunConfig.from_dict(dict(self.base))
        except InputError as exc:
            raise ValueError(f"base.{exc}") from None

    def baseline_run(self) -> RunConfig:
        """The reference run of the indices (Eqs. 14, 16, 17: the normal train at 30 km/h)."""
        return self.base_run().updated(**self.baseline)

    @property
    def axes(self) -> tuple[str, ...]:
        """The varied inputs, in file order."""
        return tuple(self.vary)

    def surrogate_inputs(self) -> tuple[str, ...]:
        """Inputs of the surrogates, in the column order of the fit: [surrogate] inputs, else the numeric varied
        inputs with speed first and flat length second, as :data:`trackdamage.paper.FIT_COLUMNS` (the DACE search is
        not invariant to the column order, and this order reproduces the paper's printed theta, Section 4.2)."""
        if self.surrogate.inputs is not None:
            return self.surrogate.inputs
        numeric = [k for k in self.vary if self.is_numeric(k)]
        first = [k for k in ("speed_kmh", "flat_length_mm") if k in numeric]
        return tuple(first + [k for k in numeric if k not in first])

    # --- I/O ---------------------------------------------------------------------------------------------------
    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "CampaignConfig":
        """Validate a mapping; raise :class:`InputError` naming the bad key and value.

        Parameters
        ----------
        data : dict
            Campaign configuration keys and values (km/h, mm, as the fields of this class).

        Returns
        -------
        CampaignConfig
        """
        return validated(cls, data)

    @classmethod
    def from_toml(cls, path: str | Path) -> "CampaignConfig":
        """Read and validate a campaign TOML file.

        Parameters
        ----------
        path : str or pathlib.Path
            The TOML file.

        Returns
        -------
        CampaignConfig
        """
        return cls.from_dict(read_toml(path))

    def with_overrides(
        self,
        *,
        speeds: list[float] | None = None,
        flat_lengths: list[float] | None = None,
        distance_m: float | None = None,
        vary: dict[str, list[Any]] | None = None,
        base: dict[str, Any] | None = None,
        replicates: int | None = None,
    ) -> "CampaignConfig":
        """A copy for a quick study: replace the levels of some inputs (the design becomes a grid), or base values,
        or the number of replicates.

        Parameters
        ----------
        speeds : list of float, optional
            Speed levels [km/h].
        flat_lengths : list of float, optional
            Flat length levels [mm].
        distance_m : float, optional
            Distance run per simulation [m].
        vary : dict of str to list, optional
            Levels of other inputs, in their units.
        base : dict, optional
            Base values of run configuration keys.
        replicates : int, optional
            Replicates per design point.

        Returns
        -------
        CampaignConfig
        """
        data = self.model_dump(mode="python")
        if replicates is not None:
            data["replicates"] = replicates
        new_vary = dict(vary or {})
        if speeds is not None:
            new_vary["speed_kmh"] = list(speeds)
        if flat_lengths is not None:
            new_vary["flat_length_mm"] = list(flat_lengths)
        for key, values in new_vary.items():
            data["vary"][key] = {"values": list(values)}
            data["base"].pop(key, None)
        if new_vary and data["design"]["kind"] != "grid":
            data["design"] = {"kind": "grid"}
        new_base = dict(base or {})
        if distance_m is not None:
            new_base["distance_m"] = distance_m
        for key, value in new_base.items():
            if key in data["vary"]:
                raise InputError(f"{key!r} is varied in this campaign; it cannot be overridden in [base]")
            data["base"][key] = value
        return CampaignConfig.from_dict(_drop_none(data))


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _flatten_defect_keys(table: dict[str, Any]) -> dict[str, Any]:
    """``{"defects": {"0": {"amplitude_mm": x}}}`` (TOML's unquoted dotted key) -> ``{"defects.0.amplitude_mm": x}``;
    a ``defects`` list (a whole new defect list) is kept as it is."""
    out: dict[str, Any] = {}
    for key, value in table.items():
        if key == "defects" and isinstance(value, dict):
            for idx, params in value.items():
                if not isinstance(params, dict):
                    raise ValueError(f"defects.{idx}: expected a table of defect parameters, got {params!r}")
                for name, v in params.items():
                    out[f"defects.{idx}.{name}"] = v
        else:
            out[key] = value
    return out


def _drop_none(data: Any) -> Any:
    if isinstance(data, dict):
        return {k: _drop_none(v) for k, v in data.items() if v is not None}
    return data


def load_campaign(path: str | Path) -> CampaignConfig:
    """Read and validate a campaign TOML file.

    Parameters
    ----------
    path : str or pathlib.Path
        The TOML file.

    Returns
    -------
    CampaignConfig
    """
    return CampaignConfig.from_toml(path)
