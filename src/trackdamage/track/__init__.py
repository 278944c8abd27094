"""Track models: the moving track of the paper (rail + sleeper + ground under each wheelset)."""

from . import curve as _curve  # noqa: F401  (registers the built-in "curve" layout)
from .moving_track import build_moving_track, rail_point_stiffness

__all__ = ["build_moving_track", "rail_point_stiffness"]
