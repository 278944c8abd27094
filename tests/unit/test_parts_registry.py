"""Registration of model variants and track layouts: names, bad input in one line, the slot tables by name."""

from __future__ import annotations

import numpy as np
import pytest

import trackdamage as td
from trackdamage.errors import InputError
from trackdamage.simulation import Simulation
from trackdamage.solver.slots import COMMON_FLOATS, SlotTable, table
from trackdamage.solver.variants import get_variant, register_variant, variant_names
from trackdamage.track.layout import TrackLayout, get_layout, register_layout


def test_builtin_variants_and_unknown_names():
    assert {"full", "vertical"} <= set(variant_names())
    with pytest.raises(InputError, match="unknown model 'nope'; valid: full, vertical"):
        get_variant("nope")
    with pytest.raises(InputError, match="model must be one of"):
        Simulation(td.RunConfig(), model="nope")
    with pytest.raises(InputError, match="needs a ModelVariant"):
        register_variant("full")


def test_slot_tables_by_name():
    t = table("P", "NP", ("A", "m", "first"), ("B", "s", "second"))
    assert t.index("B") == 1 and t.constants() == {"P_A": 0, "P_B": 1, "NP": 2}
    assert "| 1 | `P_B` | s | second |" in t.markdown()
    with pytest.raises(KeyError, match="no slot 'C'"):
        t.index("C")
    with pytest.raises(ValueError, match="duplicate slots"):
        SlotTable("P", "NP", t.slots + t.slots[:1])
    full = get_variant("full")
    assert full.floats.names[:len(COMMON_FLOATS)] == COMMON_FLOATS.names
    sim = Simulation(td.RunConfig(distance_m=10.0, irregularity="none"), model="vertical")
    sim.model.set(V=12.5, NX=5)
    assert sim.model.get("V") == 12.5 and sim.model.get("NX") == 5
    with pytest.raises(KeyError, match="has no slot 'TAB_S0'"):  # a full-model slot on the vertical model
        sim.model.set(TAB_S0=0.0)


class _Canted(TrackLayout):
    def cant(self, s):
        return np.full_like(np.asarray(s, dtype=float), 0.01)


def test_layout_registry_and_bad_layouts():
    assert callable(get_layout("straight"))
    with pytest.raises(InputError, match="unknown track layout 'nope'; valid: straight"):
        get_layout("nope")
    with pytest.raises(InputError, match="unknown track layout 'nope'"):
        td.RunConfig(layout="nope")
    with pytest.raises(InputError, match="must be callable"):
        register_layout("x", 3)
    # the vertical model is a tangent-track model: a cant (or a curve) is refused in one line
    with pytest.raises(InputError, match="tangent-track model"):
        Simulation(td.RunConfig(distance_m=10.0), model="vertical", layout=_Canted())
    # a default-layout config keeps its run id (the field is left out of the hash)
    assert "layout" not in td.RunConfig().model_dump()


def test_a_registered_layout_is_used_by_name():
    register_layout("test_canted", lambda config, length, dx, band: _Canted())
    try:
        sim = Simulation(td.RunConfig(distance_m=10.0, layout="test_canted"))
        assert isinstance(sim.layout, _Canted) and sim.model.get("CURVED") == 1
        assert "layout" in td.RunConfig(layout="test_canted").model_dump()
    finally:
        from trackdamage.track import layout as L

        L._LAYOUTS.pop("test_canted", None)
