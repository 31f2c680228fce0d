"""hmsph.framework.checks: each check returns the value it accepts and raises a
ValueError that starts with the option's name for one it refuses."""
import math

import numpy as np
import pytest

from hmsph.framework import checks


def test_accepted_values_come_back_as_numbers():
    assert checks.number("x", 3) == 3.0 and isinstance(checks.number("x", 3), float)
    assert checks.number("x", np.float32(0.5)) == 0.5
    assert checks.positive("spacing", 0.002, "m") == 0.002
    assert checks.non_negative("hold", 0) == 0.0
    assert checks.integer("threads", np.int64(4), 1) == 4
    assert checks.in_range("damping", 0.0, 0, 1) == 0.0
    assert checks.in_range("courant", 1.0, 0, 1, low_open=True, high_open=False) == 1.0
    assert checks.shrinkage("shrinkage", -0.05) == -0.05
    assert checks.shrinkage("shrinkage", -0.4999) == -0.4999


@pytest.mark.parametrize(
    "check, args, message",
    [
        (checks.number, ("gwc", "80"), "gwc must be a finite number, got '80'"),
        (checks.number, ("gwc", True), "gwc must be a finite number, got True"),
        (checks.number, ("gwc", math.nan), "gwc must be a finite number, got nan"),
        (checks.positive, ("spacing", 0.0, "m"), "spacing must be positive [m], got 0.0"),
        (checks.positive, ("--thickness", -8.0, "mm"), "--thickness must be positive [mm], got -8.0"),
        (checks.positive, ("spacing", math.inf, "m"), "spacing must be a finite number [m], got inf"),
        (checks.non_negative, ("hold", -1e-9, "s"), "hold must be >= 0 [s], got -1e-09"),
        (checks.integer, ("vtk_every", 2.0), "vtk_every must be an integer, got 2.0"),
        (checks.integer, ("threads", False), "threads must be an integer, got False"),
        (checks.integer, ("threads", 0, 1), "threads must be >= 1, got 0"),
        (checks.in_range, ("damping", 1.0, 0, 1), "damping must be in [0, 1), got 1.0"),
        (checks.in_range, ("damping", -0.1, 0, 1), "damping must be in [0, 1), got -0.1"),
        (checks.in_range, ("scatter", 1.5, 0, 1), "scatter must be in [0, 1), got 1.5"),
    ],
)
def test_refused_values_name_the_option(check, args, message):
    with pytest.raises(ValueError) as e:
        check(*args)
    assert str(e.value) == message


def test_range_ends():
    with pytest.raises(ValueError, match=r"courant must be in \(0, 1\]"):
        checks.in_range("courant", 0.0, 0, 1, low_open=True, high_open=False)
    assert checks.in_range("scatter", 1.0, 0, 1, high_open=False) == 1.0
    with pytest.raises(ValueError, match=r"mass_scaling must be in \[1, inf\)"):
        checks.in_range("mass_scaling", 0.5, 1, math.inf)


@pytest.mark.parametrize("value", [0.0, 0.05, -0.5, -0.9, -1.0])
def test_shrinkage_is_a_negative_strain_above_minus_one_half(value):
    with pytest.raises(
        ValueError, match=r"^top_shrinkage must be a negative volumetric strain in \(-0.5, 0\)"
    ):
        checks.shrinkage("top_shrinkage", value)
    assert checks.SHRINKAGE_RANGE == (-0.5, 0.0)
