"""Materials: the numbers the method quotes for them (doc/physics.md).

Each quoted value has two significant figures, so it is checked to half a unit of its
last digit (e.g. E "about 0.33 MPa" -> |E - 0.33 MPa| <= 0.005 MPa), and the formulas
themselves are checked to round-off.
"""

import json
import math

import numpy as np
import pytest

from hmsph import materials as mat
from hmsph.materials import (
    disc_material,
    disc_shrinkage,
    gwc_from_shrinkage,
    slurry_density,
    werribee_clay,
    werribee_clay_at_shrinkage,
)
from hmsph.samples import disc, werribee_bar


def test_werribee_laws_exact():
    for gwc in (5.0, 30.0, 80.0, 100.0):
        m = werribee_clay(gwc)
        assert m.young == pytest.approx(1256e6 * math.exp(-0.1029 * gwc), rel=1e-12)
        assert m.G_I == pytest.approx(3063.0 * math.exp(-0.1469 * gwc), rel=1e-12)
        assert m.tensile_strength == pytest.approx(5331.9e3 * math.exp(-0.111 * gwc), rel=1e-12)
        assert m.cohesion == m.tensile_strength
        assert m.G_II == m.G_I
        assert m.poisson == 0.3
        assert m.friction_angle_deg == 30.0
        assert m.friction_angle == pytest.approx(math.pi / 6)
        assert m.gwc == gwc


def test_werribee_at_80_matches_method_md():
    m = werribee_clay(80.0)
    assert abs(m.young - 0.33e6) <= 0.005e6  # "about 0.33 MPa"   (0.334)
    assert abs(m.G_I - 0.024) <= 0.0005  # "about 0.024 N/m"  (0.0241)
    assert abs(m.tensile_strength - 0.74e3) <= 0.005e3  # "about 0.74 kPa"  (0.742)
    assert abs(m.characteristic_length - 0.015) <= 0.0005  # "about 15 mm" (14.6)
    assert abs(m.density - 1540.0) <= 5.0  # "about 1540"       (1538.0)
    assert m.density == pytest.approx(1000 * 1.8 / (0.8 + 1 / 2.7), rel=1e-12)
    assert abs(m.p_wave_speed - 17.0) <= 0.5  # "about 17 m/s"     (17.1)
    assert abs(m.first_crack_strain - 0.0016) <= 0.00005  # "0.16 %"        (0.155 %)


def test_derived_quantities_formulas():
    m = werribee_clay(80.0)
    E, nu, rho = m.young, m.poisson, m.density
    K, G = E / (3 * (1 - 2 * nu)), E / (2 * (1 + nu))
    assert m.bulk_modulus == pytest.approx(K)
    assert m.shear_modulus == pytest.approx(G)
    assert m.p_wave_speed == pytest.approx(math.sqrt((K + 4 * G / 3) / rho), rel=1e-12)
    assert mat.p_wave_speed(E, nu, rho) == pytest.approx(m.p_wave_speed)
    assert mat.characteristic_length(E, m.G_I, m.tensile_strength) == pytest.approx(
        E * m.G_I / m.tensile_strength**2
    )
    assert mat.first_crack_strain(m.tensile_strength, E, nu) == pytest.approx(
        m.tensile_strength * (1 - nu) / E
    )
    # The method's time step scale: dt ~ 4e-5 s at 2 mm spacing (h = 1.3 dx, CFL 0.25).
    dt = 0.25 * 1.3 * 0.002 / m.p_wave_speed
    assert 3e-5 < dt < 5e-5


def test_drier_is_stiffer_and_stronger():
    wet, dry = werribee_clay(80), werribee_clay(40)
    assert dry.young > wet.young
    assert dry.tensile_strength > wet.tensile_strength
    assert dry.G_I > wet.G_I


def test_as_dict_plain_and_complete():
    d = werribee_clay(80).as_dict()
    assert set(d) == {
        "name",
        "young",
        "poisson",
        "tensile_strength",
        "cohesion",
        "friction_angle_deg",
        "G_I",
        "G_II",
        "density",
        "gwc",
    }
    json.dumps(d)
    assert d["friction_angle_deg"] == 30.0


@pytest.mark.parametrize("gwc", [0.8, 4.9, 100.5, 150.0, -5.0, float("nan"), float("inf")])
def test_gwc_out_of_range(gwc):
    with pytest.raises(ValueError, match="gwc") as err:
        werribee_clay(gwc)
    assert repr(gwc) in str(err.value)


def test_gwc_range_ends_accepted():
    lo, hi = mat.GWC_RANGE
    assert (lo, hi) == (5.0, 100.0)
    werribee_clay(lo)
    werribee_clay(hi)
    with pytest.raises(ValueError, match="gwc"):
        werribee_clay("80")


def test_drying_path_saturated():
    assert gwc_from_shrinkage(0.0) == pytest.approx(80.0)
    # Saturated: volume proportional to 1 + w Gs.
    for eps in (-0.01, -0.05, -0.2):
        w = gwc_from_shrinkage(eps) / 100
        assert (1 + w * 2.7) / (1 + 0.8 * 2.7) - 1 == pytest.approx(eps, rel=1e-12)
    arr = gwc_from_shrinkage(np.array([0.0, -0.02]))
    assert arr.shape == (2,)
    assert arr[1] == pytest.approx(80 - 2 * 3.16 / 2.7, rel=1e-12)
    m = werribee_clay_at_shrinkage(-0.02)
    assert m.gwc == pytest.approx(77.659, abs=1e-3)
    assert m.young > werribee_clay(80).young
    with pytest.raises(ValueError, match="gwc"):
        werribee_clay_at_shrinkage(-0.9)  # would dry below 5 %


def test_slurry_density():
    assert slurry_density(0.0) == pytest.approx(2700.0)
    assert slurry_density(80.0) == pytest.approx(1537.97, abs=0.01)
    with pytest.raises(ValueError, match="gwc"):
        slurry_density(float("nan"))


def test_disc_material():
    m = disc_material()
    assert (m.young, m.poisson, m.tensile_strength, m.G_I) == (4.0e6, 0.2, 4.0e3, 0.4)
    assert m.cohesion == m.tensile_strength and m.G_II == m.G_I
    assert m.friction_angle_deg == 30.0
    assert m.density == pytest.approx(slurry_density(80.0))
    assert disc_material(density=1800.0).density == 1800.0
    assert m.first_crack_strain == pytest.approx(4e3 * 0.8 / 4e6)


def test_disc_shrinkage_profile():
    d = disc(thickness=0.008, spacing=0.001)
    eps = disc_shrinkage(d)
    real = ~d.is_virtual
    top = real & (d.layer == d.nz - 1)
    bottom = real & (d.layer == 0)
    assert np.allclose(eps[top], -0.02)
    assert np.allclose(eps[bottom], -0.01)
    assert np.all(eps[~real] == 0.0)
    # Linear in height.
    z = d.height[real]
    a, b = np.polyfit(z, eps[real], 1)
    assert np.allclose(eps[real], a * z + b, atol=1e-15)
    assert a < 0
    single = werribee_bar(thickness=0.001, spacing=0.001)
    assert np.allclose(disc_shrinkage(single)[~single.is_virtual], -0.02)
    lin = mat.linear_shrinkage([0.0, 0.5, 1.0], 0.0, 1.0)
    assert np.allclose(lin, [-0.01, -0.015, -0.02])


@pytest.mark.parametrize(
    "field, value",
    [
        ("young", -1.0),
        ("poisson", 0.5),
        ("density", float("nan")),
        ("G_I", 0.0),
        ("friction_angle_deg", 90.0),
    ],
)
def test_material_validation(field, value):
    kwargs = werribee_clay(80).as_dict()
    kwargs[field] = value
    with pytest.raises(ValueError, match=field):
        mat.Material(**kwargs)


def test_weibull_modulus_gives_the_asked_coefficient_of_variation():
    for cov, m_expected in ((0.1, 12.153), (0.2, 5.797)):
        m = mat.weibull_modulus(cov)
        assert m == pytest.approx(m_expected, abs=1e-3)
        g1, g2 = math.gamma(1 + 1 / m), math.gamma(1 + 2 / m)
        assert math.sqrt(g2 / g1**2 - 1) == pytest.approx(cov, rel=1e-6)
    with pytest.raises(ValueError, match="scatter"):
        mat.weibull_modulus(1.5)


def test_strength_field_has_the_asked_statistics_and_is_reproducible():
    from scipy import stats

    rng = np.random.default_rng(0)
    x = rng.uniform(0, 0.2, size=(20000, 3))
    f = mat.strength_field(x, 0.15, seed=7)
    # mean 1, CoV 0.15: sampling errors of 20000 draws are 0.1 % and 0.5 %
    assert f.mean() == pytest.approx(1.0, abs=0.004)
    assert f.std() / f.mean() == pytest.approx(0.15, rel=0.03)
    # and Weibull: Kolmogorov-Smirnov against the distribution asked for
    m = mat.weibull_modulus(0.15)
    scale = 1 / math.gamma(1 + 1 / m)
    assert stats.kstest(f, "weibull_min", args=(m, 0, scale)).pvalue > 0.01
    # same seed: the same bits; another seed: another field
    assert np.array_equal(f, mat.strength_field(x, 0.15, seed=7))
    assert not np.array_equal(f, mat.strength_field(x, 0.15, seed=8))
    assert np.all(mat.strength_field(x, 0.0) == 1.0)


def test_correlated_strength_field_keeps_its_marginal_and_decays_over_the_length():
    # a lattice of 2 mm points; the correlation of the underlying Gaussian field at
    # l_c = 6 mm is exp(-(r/l_c)^2): 0.89 at 2 mm, 0.64 at 4 mm, 0.37 at 6 mm
    g = np.arange(12) * 0.002
    x = np.array(np.meshgrid(g, g, g[:6], indexing="ij")).reshape(3, -1).T
    fields = np.array([mat.strength_field(x, 0.1, correlation_length=0.006, seed=s) for s in range(200)])
    from scipy.special import ndtri

    m = mat.weibull_modulus(0.1)
    u = 1 - np.exp(-((fields * math.gamma(1 + 1 / m)) ** m))
    z = ndtri(u)  # back to the Gaussian field
    assert z.var(axis=0).mean() == pytest.approx(1.0, abs=0.03)  # unit variance at every point
    centre = np.argmin(np.linalg.norm(x - x.mean(axis=0), axis=1))
    d = np.linalg.norm(x - x[centre], axis=1)
    corr = [np.mean(z[:, centre] * z[:, k]) for k in range(len(x))]
    for r, expected in ((0.002, 0.89), (0.004, 0.64), (0.006, 0.37)):
        near = [c for c, dd in zip(corr, d) if abs(dd - r) < 1e-6]
        assert np.mean(near) == pytest.approx(expected, abs=0.12), r
    with pytest.raises(ValueError, match="correlation_length"):
        mat.strength_field(x, 0.1, correlation_length=-1)
    with pytest.raises(ValueError, match="seed"):
        mat.strength_field(x, 0.1, seed=-2)


def test_strength_field_summed_in_blocks_is_the_one_sum_bit_for_bit_in_a_fraction_of_the_memory():
    import tracemalloc

    from scipy.spatial import cKDTree

    g = np.arange(40) * 0.002  # a 40 x 40 x 8 lattice at 2 mm, l_c = 4 mm: 12,800 points
    x = np.array(np.meshgrid(g, g, g[:8], indexing="ij")).reshape(3, -1).T
    z = np.random.default_rng(3).standard_normal(len(x))
    ell = 0.002  # the kernel's standard deviation, l_c / 2; pairs within 3 ell

    # every term in one go: each point's pairs as the first point, as the second, itself
    pairs = cKDTree(x).query_pairs(3.0 * ell, output_type="ndarray")
    n = len(x)
    i = np.concatenate([pairs[:, 0], pairs[:, 1], np.arange(n)])
    j = np.concatenate([pairs[:, 1], pairs[:, 0], np.arange(n)])
    w = np.exp(-0.5 * np.sum((x[i] - x[j]) ** 2, axis=1) / ell**2)
    whole = np.bincount(i, weights=w * z[j], minlength=n) / np.sqrt(
        np.bincount(i, weights=w**2, minlength=n)
    )
    del i, j, w
    terms = 2 * len(pairs) + n
    assert terms > 1_000_000

    peaks = {}
    for block in (10 * terms, 100_000, 7_919):
        tracemalloc.start()
        got = mat._smoothed_normal(x, z, ell, block_entries=block)
        peaks[block] = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        assert got.tobytes() == whole.tobytes(), block
    # one block holds every term's temporaries (some 65 bytes a term); blocks of 100,000
    # terms hold the pair list (16 bytes a pair) and one block's
    assert peaks[10 * terms] > 40 * terms
    assert peaks[100_000] < 0.35 * peaks[10 * terms]
    assert peaks[100_000] < 16 * len(pairs) + 200 * 100_000 + 40 * n
