"""Physical and geometric constants shared by the engine and its checks (SI units).

Kept in a module of their own, below everything else, so that a check (e.g. :mod:`trackdamage.preflight`) can use the
engine's values without importing the engine.
"""

from __future__ import annotations

__all__ = ["GRAVITY", "FLANGE_BACK_SPACING"]

#: gravitational acceleration (m/s^2): standard gravity 9.80665 m/s^2 (CGPM 1901) rounded to 9.81, as in the
#: engine's equations of motion (the value every golden run was computed with)
GRAVITY = 9.81
#: wheelset flange back spacing (m): 1360 mm, EN 13715 / UIC 510-2 nominal (the contact tables' wheel placement)
FLANGE_BACK_SPACING = 1.360
