"""Fixed-step compiled integration of multibody models described as data.

* :mod:`.system`: bodies, DOF map, force elements (conventions for axes and signs live there);
* :mod:`.slots`: the slot tables (names, units) of the compiled kernels;
* :mod:`.variants`: the model variants (``vertical``, ``full``), each its slot tables and compiled right-hand side;
* :mod:`.model`: the one builder (:func:`build_model`) and the model's arrays;
* :mod:`.equilibrium`: the one static-equilibrium solver;
* :mod:`.stepper`: the one compiled RK4 stepper; :mod:`.integrate`: chunked integration into :class:`Histories`;
* :mod:`.reference`: the pure-Python twins of the compiled code.
"""

from .equilibrium import static_equilibrium
from .histories import Histories
from .integrate import integrate
from .model import Model, build_model
from .system import Body, DofMap, ForceElement, pack_elements, stiffness_matrix

__all__ = ["Body", "DofMap", "ForceElement", "Histories", "Model", "build_model", "integrate", "pack_elements",
           "static_equilibrium", "stiffness_matrix"]
