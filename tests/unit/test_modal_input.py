"""Bad input to the modal analysis raises InputError naming the value, before any model is built."""

import math

import numpy as np
import pytest

from trackdamage.errors import InputError
from trackdamage.analysis.modal import LinearModel, body_kind, linear_critical_speed, modal_analysis


@pytest.mark.parametrize("speed", [0.0, -30.0, math.nan, math.inf, "fast"])
def test_bad_speed(speed):
    with pytest.raises(InputError, match="speed"):
        modal_analysis(speed)


@pytest.mark.parametrize("max_hz", [0.0, -1.0, math.nan, "x"])
def test_bad_max_hz(max_hz):
    with pytest.raises(InputError, match="max_hz"):
        modal_analysis(90.0, max_hz=max_hz)


def test_bad_critical_speed_bracket():
    with pytest.raises(InputError, match="lo"):
        linear_critical_speed(300.0, 100.0)


def test_holding_unknown_or_all_dofs():
    lin = LinearModel(np.ones(2), np.eye(2), np.zeros((2, 2)), ["a.y", "a.yaw"], ["a", "a"], ["y", "yaw"], 1.0,
                      np.zeros(2), np.zeros(2), np.zeros(0))
    with pytest.raises(InputError, match="nobody"):
        lin.clamped(["nobody"])
    with pytest.raises(InputError, match="every DOF"):
        lin.clamped(["a"])
    assert lin.clamped(["a.yaw"]).labels == ["a.y"]


def test_body_kind():
    assert [body_kind(b) for b in ("carbody", "bogie2", "wheelset4", "rail3L", "sleeper1")] == [
        "carbody", "bogie", "wheelset", "rail", "sleeper"]
