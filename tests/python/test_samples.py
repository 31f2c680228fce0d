"""Sample builders: the paper's particle counts, the lattice
geometry, and bad input."""

import math
import subprocess
import sys
import time

import numpy as np
import pytest

from conftest import PY
from hmsph import samples
from hmsph.samples import boundary_count, disc, grid_count, werribee_bar

# Table 1 of the paper (h = 16 mm): spacing -> (real grid, real count, boundary count).
TABLE1 = {
    0.0008: ((313, 37, 20), 231_620, 41_022),
    0.0009: ((278, 33, 18), 165_132, 33_111),
    0.0010: ((250, 30, 16), 120_000, 27_648),
    0.0014: ((179, 21, 11), 41_349, 14_904),
}


@pytest.mark.parametrize("spacing", sorted(TABLE1))
def test_table1_counts_exact(spacing):
    grid, n_real, n_boundary = TABLE1[spacing]
    bar = werribee_bar(length=0.25, width=0.03, thickness=0.016, spacing=spacing)
    assert (bar.nx, bar.ny, bar.nz) == grid
    assert bar.n_real == n_real
    assert bar.n_virtual == n_boundary
    assert abs(bar.n_real - n_real) <= 0.005 * n_real  # the tolerance, met exactly
    nb = (math.floor(0.25 / spacing + 6 + 1e-9), math.floor(0.03 / spacing + 6 + 1e-9), 3)
    assert bar.boundary_counts == nb
    assert bar.n_particles == n_real + n_boundary


@pytest.mark.parametrize("thickness, n_real", [(0.008, 115_810), (0.012, 173_715)])
def test_thin_bars_at_0p8mm(thickness, n_real):
    bar = werribee_bar(thickness=thickness, spacing=0.0008)
    assert bar.n_real == n_real
    assert (bar.nx, bar.ny) == (313, 37)
    assert bar.nz == round(thickness / 0.0008)


def test_grid_count_rounding_rule():
    # Nearest integer; an exact tie goes to the odd neighbour.
    assert grid_count(0.25, 0.0008) == 313  # 312.5
    assert grid_count(0.03, 0.0008) == 37  # 37.5
    assert grid_count(0.0025, 0.001) == 3  # 2.5
    assert grid_count(0.0035, 0.001) == 3  # 3.5
    assert grid_count(0.016, 0.0009) == 18  # 17.8
    assert grid_count(0.016, 0.0014) == 11  # 11.4
    # Exact despite floating point: 0.3/0.1 = 2.9999999999999996, 0.008/0.0008 == 10.
    assert grid_count(0.3, 0.1) == 3
    assert grid_count(0.008, 0.0008) == 10
    assert grid_count(0.016, 0.0008) == 20
    assert grid_count(0.0004, 0.001) == 1  # never zero
    assert boundary_count(0.25, 0.0008) == 318
    assert boundary_count(0.25, 0.001) == 256
    assert boundary_count(0.03, 0.0009) == 39


def test_python_round_would_miss_table1():
    # Documents why the rule exists: round-half-even misses 0.8 mm by about 2.4 %.
    n = round(0.25 / 0.0008) * round(0.03 / 0.0008) * round(0.016 / 0.0008)
    assert n == 237_120
    assert 0.023 < (n - 231_620) / 231_620 < 0.025


@pytest.mark.parametrize("spacing", [0.0008, 0.0014])
def test_bar_geometry(spacing):
    L, b, h = 0.25, 0.03, 0.016
    bar = werribee_bar(L, b, h, spacing)
    dx = bar.spacing
    real, virt = bar.real_positions, bar.virtual_positions
    # Real cells centred on the footprint; base at z = 0; cell centres.
    assert np.allclose(real.mean(axis=0)[:2], [L / 2, b / 2], atol=1e-12)
    assert real[:, 2].min() == pytest.approx(dx / 2)
    assert real[:, 2].max() == pytest.approx((bar.nz - 0.5) * dx)
    assert bar.top == pytest.approx(bar.nz * dx)
    xs = np.unique(np.round(real[:, 0] / dx, 6))
    assert np.allclose(np.diff(xs), 1.0)
    assert len(xs) == bar.nx
    # Mirror symmetry about the mid-planes.
    mirrored = np.column_stack([L - real[:, 0], b - real[:, 1], real[:, 2]])

    def key(p):
        return np.round(p / dx * 4).astype(np.int64)  # centres on dx/4 multiples

    assert set(map(tuple, key(mirrored))) == set(map(tuple, key(real)))
    # Virtual layers under the base.
    assert np.allclose(np.unique(np.round(virt[:, 2] / dx, 6)), [-2.5, -1.5, -0.5])
    assert np.allclose(virt.mean(axis=0)[:2], [L / 2, b / 2], atol=1e-12)
    # They reach beyond the real lattice by at least 2.5 spacings on every side, and
    # their cells stay inside the box extended by three spacings around the footprint.
    for axis, extent in ((0, L), (1, b)):
        assert virt[:, axis].min() <= real[:, axis].min() - 2.5 * dx + 1e-12
        assert virt[:, axis].max() >= real[:, axis].max() + 2.5 * dx - 1e-12
        assert virt[:, axis].min() - dx / 2 >= -3 * dx - 1e-12
        assert virt[:, axis].max() + dx / 2 <= extent + 3 * dx + 1e-12
    # Footprint is the outline of the real cells.
    x0, x1, y0, y1 = bar.footprint
    assert x1 - x0 == pytest.approx(bar.nx * dx)
    assert y1 - y0 == pytest.approx(bar.ny * dx)


def test_layers_and_heights():
    bar = werribee_bar(spacing=0.001)
    real = ~bar.is_virtual
    assert np.array_equal(bar.height, bar.positions[:, 2])
    assert np.allclose(bar.height[real], (bar.layer[real] + 0.5) * bar.spacing)
    assert set(np.unique(bar.layer[real])) == set(range(bar.nz))
    assert set(np.unique(bar.layer[~real])) == {-1, -2, -3}
    assert np.allclose(bar.height[~real], (bar.layer[~real] + 0.5) * bar.spacing)
    rel = bar.relative_height()
    assert rel[real].min() == 0.0 and rel[real].max() == 1.0
    assert np.isnan(rel[~real]).all()
    assert bar.is_virtual[: bar.n_real].sum() == 0  # real particles come first
    s = bar.summary()
    assert s["n_real"] == 120_000 and s["grid"] == [250, 30, 16]


@pytest.mark.parametrize("thickness", [0.004, 0.008, 0.016])
def test_disc(thickness):
    D, dx = 0.064, 0.001
    d = disc(diameter=D, thickness=thickness, spacing=dx)
    real, virt = d.real_positions, d.virtual_positions
    r = np.hypot(real[:, 0], real[:, 1])
    assert r.max() <= D / 2 + 1e-12
    assert d.nz == round(thickness / dx)
    per_layer = d.n_real / d.nz
    assert per_layer == pytest.approx(math.pi * (D / 2 / dx) ** 2, rel=0.02)
    assert np.allclose(real.mean(axis=0)[:2], 0.0, atol=1e-12)
    rv = np.hypot(virt[:, 0], virt[:, 1])
    assert rv.max() <= D / 2 + 3 * dx + 1e-12
    assert rv.max() > D / 2 + 2 * dx
    assert np.allclose(np.unique(np.round(virt[:, 2] / dx, 6)), [-2.5, -1.5, -0.5])
    assert d.dims == {"diameter": D, "thickness": thickness}
    # The virtual base lies on the same lattice as the real columns.
    xr = np.unique(np.round(real[:, 0] / dx, 6)) % 1.0
    xv = np.unique(np.round(virt[:, 0] / dx, 6)) % 1.0
    assert np.allclose(np.unique(np.round(xr, 6)), np.unique(np.round(xv, 6)))


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(spacing=0.02), "spacing"),  # larger than the thickness
        (dict(thickness=0.0), "thickness"),
        (dict(length=-0.25), "length"),
        (dict(width=float("nan")), "width"),
        (dict(spacing=float("inf")), "spacing"),
        (dict(spacing=0.0), "spacing"),
        (dict(length="250"), "length"),
        (dict(thickness=True), "thickness"),
    ],
)
def test_bar_bad_input(kwargs, name):
    with pytest.raises(ValueError, match=name) as err:
        werribee_bar(**kwargs)
    value = next(iter(kwargs.values()))
    assert repr(value) in str(err.value) or str(value) in str(err.value)


def test_spacing_larger_than_thickness_message():
    with pytest.raises(ValueError, match=r"spacing=0\.02 m is larger than thickness=0\.016"):
        werribee_bar(spacing=0.02)
    with pytest.raises(ValueError, match="spacing"):
        disc(thickness=0.004, spacing=0.005)
    with pytest.raises(ValueError, match="diameter"):
        disc(diameter=float("nan"))


def test_absurd_counts_refused_before_building():
    t0 = time.perf_counter()
    with pytest.raises(ValueError, match="max_particles"):
        werribee_bar(spacing=1e-6)  # ~1e14 particles: refused, not allocated
    with pytest.raises(ValueError, match="metres"):
        werribee_bar(length=250, width=30, thickness=16, spacing=0.0008)  # mm by mistake
    with pytest.raises(ValueError, match="max_particles"):
        disc(spacing=1e-5)
    assert time.perf_counter() - t0 < 1.0
    with pytest.raises(ValueError, match="max_particles"):
        werribee_bar(spacing=0.001, max_particles=100_000)
    assert werribee_bar(spacing=0.001, max_particles=200_000).n_real == 120_000
    assert samples.MAX_PARTICLES == 5_000_000


def test_package_imports_without_yade():
    code = (
        "import sys; sys.path.insert(0, %r); import hmsph, hmsph.samples, "
        "hmsph.materials, hmsph.analysis; "
        "assert 'yade' not in sys.modules; print('ok')" % str(PY)
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


def test_base_particles_mirror_the_real_particle_at_their_reflection():
    bar = samples.werribee_bar(length=0.04, width=0.01, thickness=0.008, spacing=0.002)
    m = bar.mirror_indices()
    virt = bar.is_virtual
    assert np.all(m[~virt] == -1)
    pos = bar.positions
    mirrored = np.flatnonzero(virt & (m >= 0))
    # every virtual particle under the footprint (3 layers x 20 x 5 columns) has a mirror,
    # exactly at its reflection (the lattices line up at this spacing)
    assert len(mirrored) == 3 * bar.nx * bar.ny
    reflected = pos[mirrored] * np.array([1, 1, -1])
    assert np.abs(pos[m[mirrored]] - reflected).max() < 1e-12
    # and those of the overhang have none
    x0, x1, y0, y1 = bar.footprint
    outside = virt & ((pos[:, 0] < x0) | (pos[:, 0] > x1) | (pos[:, 1] < y0) | (pos[:, 1] > y1))
    assert outside.sum() > 0 and np.all(m[outside] == -1)


def test_a_thin_sample_leaves_the_deepest_base_layer_without_a_mirror():
    bar = samples.werribee_bar(length=0.04, width=0.01, thickness=0.004, spacing=0.002)  # 2 layers
    m = bar.mirror_indices()
    deepest = bar.is_virtual & (bar.layer == -3)
    assert np.all(m[deepest] == -1)
    assert np.count_nonzero(bar.is_virtual & (m >= 0)) == 2 * bar.nx * bar.ny


def test_mirrors_accept_the_half_spacing_offset_of_the_base_columns():
    # 0.8 mm: 313 real columns along the bar, 318 virtual ones: offset by half a spacing
    bar = samples.werribee_bar(length=0.25, width=0.004, thickness=0.0024, spacing=0.0008)
    m = bar.mirror_indices()
    mirrored = np.flatnonzero(bar.is_virtual & (m >= 0))
    d = bar.positions[m[mirrored]] - bar.positions[mirrored] * np.array([1, 1, -1])
    assert np.abs(d[:, 0]).max() == pytest.approx(0.4e-3, rel=1e-6)
    assert np.abs(d[:, 2]).max() < 1e-12
    # 314 of the 318 virtual columns lie within half a spacing of one of the 313 real ones
    assert len(mirrored) == 3 * (bar.nx + 1) * bar.ny


def test_mirror_indices_name_bad_input():
    bar = samples.werribee_bar(length=0.04, width=0.01, thickness=0.004, spacing=0.002)
    with pytest.raises(ValueError, match="normal"):
        samples.mirror_indices(bar.positions, bar.is_virtual, (0, 0, 0), (0, 0, 0), 0.002)
    with pytest.raises(ValueError, match="spacing"):
        samples.mirror_indices(bar.positions, bar.is_virtual, (0, 0, 0), (0, 0, 1), -1.0)
