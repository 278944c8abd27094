"""Fixed-step compiled integration of multibody models described as data.

* :mod:`.system`: bodies, DOF map, force elements (conventions for axes and signs live there);
* :mod:`.slots`: the slot tables (names, units) of the compiled kernels;
* :mod:`.variants`: the model variants (``vertical``, ``full``), each its slot tables and compiled right-hand side;
* :mod:`.model`: the one builder (:func:`build_model`) and the model's arrays;
* :mod:`.equilibrium`: the one static-equilibrium solver;
* :mod:`.stepper`: the one compiled RK4 stepper; :mod:`.integrator`: chunked integration into :class:`Histories`;
* :mod:`.reference`: the pure-Python twins of the compiled code.

The names below load on first use, so that importing a light submodule (e.g. :mod:`.histories`) does not compile or
load the kernels.
"""

from __future__ import annotations

import importlib

_LAZY = {
    "static_equilibrium": ".equilibrium", "Histories": ".histories", "integrate": ".integrator", "Model": ".model",
    "build_model": ".model", "Body": ".system", "DofMap": ".system", "ForceElement": ".system",
    "pack_elements": ".system", "stiffness_matrix": ".system",
}
__all__ = sorted(_LAZY)


def __getattr__(name: str):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'trackdamage.solver' has no attribute {name!r}")
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value
    return value
