"""Campaigns: the whole technique route of Ye et al. (2021), Fig. 8, in one call, resumable, serial, on a process
pool or on a Dask cluster.

>>> from trackdamage.campaign import CampaignConfig, run_campaign
>>> cfg = CampaignConfig.from_toml("examples/paper-grid.toml")            # doctest: +SKIP
>>> result = run_campaign(cfg, "out/paper-grid", executor="process")       # doctest: +SKIP

See :mod:`trackdamage.campaign.runner` for the layout of a campaign directory.

Parameters shared by the functions of this package (described here once; a function's ``Parameters`` section names
them in one grouped entry and documents only its own):

* ``cfg`` (:class:`CampaignConfig`): the validated campaign configuration.
* ``directory`` (str or pathlib.Path): the campaign folder.
* ``store`` (:class:`RunStore`): the campaign's run store.
* ``plan`` (list of :class:`PlannedRun`): the campaign's planned runs, in plan order.
* ``table`` (pandas.DataFrame): the campaign table, one row per design point (summary keys in their schema units).
* ``engine_version`` (str): version string of the engine (part of every run id).
* ``executor`` (str): ``"serial"``, ``"process"`` or ``"dask"``.
* ``workers`` (int): number of worker processes.
* ``scheduler`` (str or None): address of a dask scheduler.
* ``run_fn`` (callable or None): run function ``config dict -> summary dict``; default (None) the engine.
* ``client`` (dask.distributed.Client or None): an existing dask client.
* ``retry_failed`` (bool): run failed runs again.
* ``progress`` (bool or None): draw the progress line (None: on a terminal).
"""

from .config import CampaignConfig, DesignSpec, SurrogateSpec, VarySpec, load_campaign
from .design import PlannedRun, design_points, plan_runs
from .executors import engine_run, execute_task
from .report import make_report, report_from_directory
from .runner import CampaignResult, campaign_status, read_plan, run_campaign
from .store import RunStore, StoreError, quarantined, write_json_atomic
from .table import build_table, read_dataset, read_table, table_to_dataset, write_table

__all__ = [
    "CampaignConfig",
    "CampaignResult",
    "DesignSpec",
    "PlannedRun",
    "RunStore",
    "StoreError",
    "SurrogateSpec",
    "VarySpec",
    "build_table",
    "campaign_status",
    "design_points",
    "engine_run",
    "execute_task",
    "load_campaign",
    "make_report",
    "plan_runs",
    "quarantined",
    "read_dataset",
    "read_plan",
    "read_table",
    "report_from_directory",
    "run_campaign",
    "table_to_dataset",
    "write_json_atomic",
    "write_table",
]
