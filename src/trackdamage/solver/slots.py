"""Slot tables: the flat parameter and per-wheel arrays a compiled model variant reads, declared once with names and
units.

A compiled right-hand side sees only flat arrays (numba): ``P`` (float parameters), ``IP`` (int parameters), and per
wheel ``WI`` (int columns, mostly DOF indices) and ``WF`` (float columns); it writes per-wheel outputs ``wout``. Each
array's layout is a :class:`SlotTable`: an ordered list of :class:`Slot` (name, unit, meaning). A variant module
declares its tables once, as the common slots every variant shares (:data:`COMMON_FLOATS` ...) followed by its own,
and turns them into the module constants its kernel uses (``P_V``, ``I_NIRR``, ``W_Z``, ``O_Q`` ...) with
:meth:`SlotTable.constants`; Python code sets slots by name (:meth:`trackdamage.solver.model.Model.set`), never by
index.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Slot:
    """One slot: ``name`` (upper case, as in the kernel after the table's prefix), ``unit`` (SI, "1" for a number,
    "-" for an index or a flag) and ``meaning`` (one line)."""

    name: str
    unit: str
    meaning: str


@dataclass(frozen=True)
class SlotTable:
    """An ordered slot layout: ``prefix`` of the kernel constants (``"P"`` gives ``P_<NAME>``), its ``size_name``
    (the constant holding the number of slots, e.g. ``"NP"``) and the slots."""

    prefix: str
    size_name: str
    slots: tuple[Slot, ...]

    def __post_init__(self) -> None:
        names = [s.name for s in self.slots]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"slot table {self.prefix}: duplicate slots {dup}")

    def index(self, name: str) -> int:
        """Position of slot ``name``; KeyError naming the valid slots if there is none.

        Parameters
        ----------
        name : str
            Slot name.

        Returns
        -------
        int
        """
        for i, s in enumerate(self.slots):
            if s.name == name:
                return i
        raise KeyError(f"no slot {name!r} in table {self.prefix} (slots: {', '.join(self.names)})")

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.slots)

    def __len__(self) -> int:
        return len(self.slots)

    def constants(self) -> dict[str, int]:
        """Kernel constants: ``{prefix_NAME: index}`` and ``{size_name: len}``."""
        out = {f"{self.prefix}_{s.name}": i for i, s in enumerate(self.slots)}
        out[self.size_name] = len(self.slots)
        return out

    def extended(self, *slots: Slot) -> "SlotTable":
        """This table followed by ``slots``.

        Parameters
        ----------
        *slots : Slot
            Slots appended to the table.

        Returns
        -------
        SlotTable
        """
        return SlotTable(self.prefix, self.size_name, self.slots + tuple(slots))

    def markdown(self) -> str:
        """The table as Markdown rows (index, constant, unit, meaning), for the docs."""
        rows = ["| # | slot | unit | meaning |", "|---|---|---|---|"]
        rows += [f"| {i} | `{self.prefix}_{s.name}` | {s.unit} | {s.meaning} |" for i, s in enumerate(self.slots)]
        return "\n".join(rows)


def table(prefix: str, size_name: str, *slots: tuple[str, str, str]) -> SlotTable:
    """A :class:`SlotTable` from (name, unit, meaning) triples.

    Parameters
    ----------
    prefix : str
        Prefix of the index constants (e.g. ``"P_"``).
    size_name : str
        Name of the size constant.
    *slots : tuple of str
        (name, unit, meaning) triples.

    Returns
    -------
    SlotTable
    """
    return SlotTable(prefix, size_name, tuple(Slot(*s) for s in slots))


#: float parameters every variant has, in this order (the variant's own follow)
COMMON_FLOATS = table(
    "P", "NP",
    ("V", "m/s", "forward speed"),
    ("R0", "m", "nominal wheel rolling radius"),
    ("CC", "N s/m", "contact damping (acts only while in contact, clipped at N >= 0)"),
    ("G", "Pa", "shear modulus of wheel and rail (FASTSIM, Kalker)"),
    ("MU", "1", "friction coefficient"),
    ("DMAX", "m", "runaway penetration limit (the run stops beyond it)"),
    ("S_START", "m", "track position of the leading wheelset at t = 0"),
    ("RAMP_T", "s", "the irregularity fades in over [0, RAMP_T] (0: no ramp)"),
    ("IRR_S0", "m", "first track position of the layout tables"),
    ("IRR_DS", "m", "spacing of the layout tables"),
    ("DEF_PHASE", "m", "rolled distance on the wheels at t = 0 (defect reference point at the bottom at 0)"),
    ("DEF_ON", "m", "travelled distance from which the wheel defects act"),
)
#: int parameters every variant has
COMMON_INTS = table(
    "I", "NI",
    ("NIRR", "-", "points of the layout tables"),
    ("DEFECTS_ON", "-", "1: the wheel defects act (from DEF_ON); 0: round wheels (static equilibrium)"),
    ("CREEP_ON", "-", "0: no creep forces (static equilibrium); 1: the creep law; 2: Kalker's linear theory"),
    ("NX", "-", "FASTSIM cells along the rolling direction"),
    ("NY", "-", "FASTSIM strips across"),
    ("ELLIPTIC", "-", "1: FASTSIM's elliptical traction bound"),
    ("CURVED", "-", "1: the layout curves or cants somewhere (the curving terms are evaluated); 0: tangent track"),
)
#: per-wheel int columns every variant has (DOF indices into q; -1 where a body lacks an optional DOF)
COMMON_WHEEL_INTS = table(
    "W", "NWI",
    ("Z", "-", "wheelset vertical DOF"),
    ("ROLL", "-", "wheelset roll DOF"),
    ("X", "-", "wheelset longitudinal DOF"),
    ("SPIN", "-", "wheelset spin DOF (rotation beyond nominal rolling)"),
    ("RAILZ", "-", "vertical DOF of the wheel's rail body"),
    ("SIDE", "-", "0 left, 1 right: row of the layout tables"),
    ("DEF", "-", "row of this wheel's defect table in the defect array, -1 for a round wheel"),
    ("DEF_N", "-", "points of this wheel's defect table"),
    ("DEF_FADE", "-", "1: the defect is not zero where it would switch on, so it acts from t = 0, faded in with the "
                      "irregularity (over RAMP_T); 0: it switches on at DEF_ON (a flat, at the top then)"),
)
#: per-wheel float columns every variant has
COMMON_WHEEL_FLOATS = table(
    "WF", "NWF",
    ("XOFF", "m", "distance of the wheel's wheelset behind the leading one"),
    ("DEF_X0", "m", "first rolled distance of the defect table"),
    ("DEF_DS", "m", "spacing of the defect table"),
    ("DEF_PERIOD", "m", "period of the defect table in the rolled distance (the wheel circumference)"),
)


__all__ = ["COMMON_FLOATS", "COMMON_INTS", "COMMON_WHEEL_FLOATS", "COMMON_WHEEL_INTS", "Slot", "SlotTable", "table"]
