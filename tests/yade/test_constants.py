"""The constants that live both in the plugin (C++) and in hmsph (Python) agree: the
defaults of FracturingSphMat are Werribee clay at GWC 80 % of hmsph.materials (the
empirical laws and the slurry density), and its smoothing ratio is
hmsph.materials.SMOOTHING_RATIO."""
import math

import pytest
from yade import wrapper

from hmsph import materials

CLAY = materials.werribee_clay(80)

#: FracturingSphMat attribute -> the hmsph.materials value it must equal.
EXPECTED = {
    "young": CLAY.young,
    "poisson": CLAY.poisson,
    "tensileStrength": CLAY.tensile_strength,
    "cohesion": CLAY.cohesion,
    "fractureEnergyI": CLAY.G_I,
    "fractureEnergyII": CLAY.G_II,
    "frictionAngle": math.radians(CLAY.friction_angle_deg),
    "density": CLAY.density,
    "smoothingRatio": materials.SMOOTHING_RATIO,
}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_fracturing_sph_mat_defaults_are_the_python_constants(name):
    mat = wrapper.FracturingSphMat()
    assert getattr(mat, name) == pytest.approx(EXPECTED[name], rel=1e-12, abs=0), name


def test_the_numbers_themselves():
    # the values the two sides share, so that a change on both sides still shows
    assert CLAY.young == pytest.approx(1256e6 * math.exp(-0.1029 * 80), rel=1e-12)
    assert CLAY.density == pytest.approx(1000 * 1.8 / (0.8 + 1 / 2.7), rel=1e-12)
    assert CLAY.density == pytest.approx(1538.0, abs=0.05)
    assert materials.SMOOTHING_RATIO == 1.3
