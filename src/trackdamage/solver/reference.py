"""The pure-Python twins of the compiled kernels: the same source, executed without numba.

Used by the tests (round-off agreement of the compiled and interpreted code) and by the benchmark.
``pure_python_kernel("stepper")`` twins the one stepper (:mod:`trackdamage.solver.stepper`),
``pure_python_kernel("trackdamage.solver.variants.full")`` (or ``"full"``, ``"vertical"``) a variant's kernel;
every twin uses the twins of :mod:`trackdamage.solver.kernel_common` and of FASTSIM.
"""

from __future__ import annotations

import importlib.util
from types import ModuleType

_cached: dict[str, ModuleType] = {}
_SHORT = {"stepper": "trackdamage.solver.stepper", "kernel_common": "trackdamage.solver.kernel_common"}


def pure_python_kernel(name: str) -> ModuleType:
    """A module object with the kernel's functions as plain Python (FASTSIM via ``fastsim_py``).

    Parameters
    ----------
    name : str
        "stepper", "kernel_common", a built-in variant name ("full", "vertical") or a variant's module path.
    """
    module = _SHORT.get(name) or (name if "." in name else f"trackdamage.solver.variants.{name}")
    if module not in _cached:
        spec = importlib.util.find_spec(module)
        if spec is None:
            raise ValueError(f"unknown kernel {name!r}")
        mod = importlib.util.module_from_spec(spec)
        mod.__TRACKDAMAGE_PURE_PYTHON__ = True
        spec.loader.exec_module(mod)
        if mod.PURE is not True:  # pragma: no cover - guards the loading trick
            raise RuntimeError("pure-Python kernel did not load in pure mode")
        _cached[module] = mod
    return _cached[module]


__all__ = ["pure_python_kernel"]
