"""Post-processing of a run: the summary and the Dataset from the solver's time histories (issue 11).

The solver integrates and returns :class:`~trackdamage.postprocess.histories.Histories`; this layer reads them with
a :class:`~trackdamage.postprocess.histories.RunContext`:

* :func:`trackdamage.postprocess.summary.summarize` -> the summary dict (damage, lateral forces, running safety);
* :func:`trackdamage.postprocess.dataset.to_dataset` -> the ``xarray.Dataset`` written to NetCDF;
* :mod:`trackdamage.postprocess.schema` -> every summary key once (unit, description, definition, models) and the
  typed :class:`~trackdamage.postprocess.schema.RunSummary`.

Importing this package loads neither numba nor xarray.
"""

from __future__ import annotations

from .histories import Histories, RunContext
from .schema import SUMMARY_SCHEMA, RunSummary, SummaryKey, keys_for, summary_keys_markdown, unit

__all__ = ["Histories", "RunContext", "RunSummary", "SummaryKey", "SUMMARY_SCHEMA", "keys_for", "unit",
           "summary_keys_markdown", "summarize", "to_dataset"]


def summarize(h, ctx, wall_s):
    """:func:`trackdamage.postprocess.summary.summarize` (imported on first use).

    Parameters
    ----------
    h, ctx, wall_s : Histories, RunContext, float
        As in :func:`trackdamage.postprocess.summary.summarize` (units there).
    """
    from .summary import summarize as _summarize

    return _summarize(h, ctx, wall_s)


def to_dataset(h, ctx, summary):
    """:func:`trackdamage.postprocess.dataset.to_dataset` (imported on first use).

    Parameters
    ----------
    h, ctx, summary : Histories, RunContext, dict
        As in :func:`trackdamage.postprocess.dataset.to_dataset` (units there).
    """
    from .dataset import to_dataset as _to_dataset

    return _to_dataset(h, ctx, summary)
