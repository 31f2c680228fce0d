"""Crack measures on synthetic crack fields with known answers.

Pixel tolerances: lengths of axis-aligned cracks are exact; a crack tip inside the
sample is within one pixel; inclined and curved cracks are within the bias of
8-neighbour step counting (5 % and 8 % here).
"""

import json
import math

import numpy as np
import pytest

from hmsph import analysis as an
from hmsph.framework import summary as run_summary
from hmsph.samples import disc, werribee_bar

L, B, H, DX = 0.25, 0.03, 0.016, 0.001  # 250 x 30 x 16 cells


@pytest.fixture(scope="module")
def bar():
    return werribee_bar(L, B, H, DX)


def cell_index(sample):
    """(i, j, k) lattice indices of every particle (real ones from 0)."""
    real = sample.real_positions
    lo = real.min(axis=0)
    return np.round((sample.positions - lo) / sample.spacing).astype(int)


def measure(sample, cracked, **kw):
    measures = kw.pop("measures", {})
    maps = an.maps_for_sample(sample, cracked, **kw)
    return maps, an.crack_measures(maps, **measures)


def transverse(sample, starts, width, depth_cells=None):
    idx = cell_index(sample)
    m = np.zeros(sample.n_particles, dtype=bool)
    for s in starts:
        m |= (idx[:, 0] >= s) & (idx[:, 0] < s + width)
    if depth_cells is not None:
        m &= idx[:, 2] >= sample.nz - depth_cells
    return m & ~sample.is_virtual


@pytest.mark.parametrize("starts", [[125], [60, 180], [40, 110, 200], [20, 60, 100, 150, 210]])
@pytest.mark.parametrize("width", [1, 2, 3])
def test_transverse_cracks_known_answers(bar, starts, width):
    k = len(starts)
    maps, r = measure(bar, transverse(bar, starts, width))
    assert maps.shape == (250, 30)
    assert r["n_transverse_cracks"] == k
    x0 = bar.real_positions[:, 0].min()
    expected_x = [x0 + DX * (s + (width - 1) / 2) for s in starts]
    assert np.allclose(r["transverse_crack_positions_m"], expected_x, atol=1e-12)
    if k >= 2:
        assert r["transverse_spacing_mean_m"] == pytest.approx(np.mean(np.diff(expected_x)))
    else:
        assert r["transverse_spacing_mean_m"] is None
    assert r["bar_length_m"] == pytest.approx(L)
    assert r["transverse_spacing_ends_m"] == pytest.approx(L / (k + 1))
    assert r["crack_intensity_factor"] == pytest.approx(k * width * DX * B / (L * B))
    assert r["crack_area_m2"] == pytest.approx(k * width * DX * B)
    assert r["total_area_m2"] == pytest.approx(L * B)
    assert r["total_crack_length_m"] == pytest.approx(k * B, abs=DX)  # stated: 1 pixel
    assert r["mean_crack_width_m"] == pytest.approx(width * DX, rel=DX / B + 1e-9)
    assert r["n_clods"] == k + 1
    assert r["n_segments"] == k
    assert r["n_junctions"] == 0
    assert r["n_ends"] == r["n_boundary_ends"] == 2 * k
    assert r["n_nodes"] == 2 * k
    assert r["crack_depth_max_m"] == pytest.approx(H)
    assert r["crack_depth_mean_m"] == pytest.approx(H)
    for c in r["transverse_cracks"]:
        assert c["span"] == 1.0
        assert c["width"] == pytest.approx(width * DX)
        assert c["depth_max"] == pytest.approx(H)


def test_odd_lattice_0p8mm():
    bar = werribee_bar(spacing=0.0008)
    maps, r = measure(bar, transverse(bar, [100, 200], 1))
    assert maps.shape == (313, 37)
    assert r["n_transverse_cracks"] == 2
    assert r["transverse_spacing_mean_m"] == pytest.approx(100 * 0.0008)
    assert r["total_crack_length_m"] == pytest.approx(2 * 37 * 0.0008)
    assert r["n_clods"] == 3


def test_uncracked(bar):
    maps, r = measure(bar, np.zeros(bar.n_particles, dtype=bool))
    assert not maps.top.any() and not maps.side.any()
    for key in (
        "crack_intensity_factor",
        "crack_area_m2",
        "total_crack_length_m",
        "mean_crack_width_m",
        "crack_depth_max_m",
        "crack_depth_mean_m",
        "n_segments",
        "n_nodes",
        "n_junctions",
        "n_ends",
        "n_transverse_cracks",
        "n_crack_pixels",
    ):
        assert r[key] == 0, key
    assert r["n_clods"] == 1
    assert r["mean_clod_area_m2"] == pytest.approx(L * B)
    assert r["transverse_spacing_ends_m"] == pytest.approx(L)
    assert r["transverse_spacing_mean_m"] is None
    assert np.all(maps.depth_profile == 0)


@pytest.mark.parametrize("width", [1, 3, 5])
def test_cross(width):
    # A square plate cut by a cross through its centre, arms reaching the edges.
    n = 61
    img = np.zeros((n, n), dtype=bool)
    c, h = n // 2, width // 2
    img[c - h : c - h + width, :] = True
    img[:, c - h : c - h + width] = True
    sk = an.skeletonize(img)
    g = an.skeleton_graph(sk, spacing=1.0, image=img, spur_length=2)
    assert g["n_junctions"] == 1
    assert g["junction_degrees"] == {"4": 1}
    assert g["n_segments"] == 4
    assert g["n_ends"] == g["n_boundary_ends"] == 4
    assert g["n_nodes"] == 5  # 1 junction + 4 end nodes
    assert g["length"] == pytest.approx(2 * n, abs=1.0)
    assert an.count_clods(img, np.ones_like(img))[0] == 4


def test_cross_on_particles():
    plate = werribee_bar(0.06, 0.06, 0.004, 0.001)
    idx = cell_index(plate)
    m = ~plate.is_virtual & ((idx[:, 0] == 30) | (idx[:, 1] == 30))
    _, r = measure(plate, m)
    assert r["bar_axis"] is None and r["n_transverse_cracks"] is None  # not a bar
    assert (r["n_junctions"], r["n_segments"], r["n_clods"]) == (1, 4, 4)
    assert r["junction_degrees"] == {"4": 1}
    assert r["total_crack_length_m"] == pytest.approx(0.12)
    assert r["crack_intensity_factor"] == pytest.approx((60 + 59) / 3600)


@pytest.mark.parametrize("width", [1, 2, 3, 5])
def test_t_junction(width):
    img = np.zeros((100, 30), dtype=bool)
    img[30 : 30 + width, :] = True  # across the width
    img[30:, 14 : 14 + width] = True  # stem to the far end
    g = an.skeleton_graph(an.skeletonize(img), spacing=1.0, image=img, spur_length=2)
    assert (g["n_junctions"], g["n_segments"], g["n_ends"]) == (1, 3, 3)
    assert g["junction_degrees"] == {"3": 1}
    assert g["length"] == pytest.approx(30 + 70, abs=3.0)
    assert an.count_clods(img, np.ones_like(img))[0] == 3


@pytest.mark.parametrize("width", [1, 3, 5])
def test_crack_with_two_tips(width):
    img = np.zeros((100, 30), dtype=bool)
    img[40 : 40 + width, 5:25] = True  # 20 pixels long, tips inside
    g = an.skeleton_graph(an.skeletonize(img), spacing=1.0, image=img, spur_length=2)
    assert (g["n_segments"], g["n_junctions"], g["n_ends"], g["n_boundary_ends"]) == (1, 0, 2, 0)
    assert g["length"] == pytest.approx(20, abs=1.0)
    assert an.count_clods(img, np.ones_like(img))[0] == 1


@pytest.mark.parametrize("width", [1, 2, 3, 4])
def test_inclined_crack(width):
    img = np.zeros((100, 30), dtype=bool)
    for j in range(30):
        i0 = int(round(35 + 0.7 * j))
        img[i0 : i0 + width, j] = True
    g = an.skeleton_graph(an.skeletonize(img), spacing=1.0, image=img, spur_length=2)
    assert (g["n_segments"], g["n_junctions"], g["n_boundary_ends"]) == (1, 0, 2)
    assert g["length"] == pytest.approx(30 * math.hypot(1, 0.7), rel=0.05)
    assert an.count_clods(img, np.ones_like(img))[0] == 2


@pytest.mark.parametrize("width", [1, 2, 3])
def test_ring(width):
    yy, xx = np.mgrid[:80, :80]
    r = np.hypot(xx - 40, yy - 40)
    img = (r >= 20) & (r < 20 + width)
    g = an.skeleton_graph(an.skeletonize(img), spacing=1.0, image=img, spur_length=2)
    assert (g["n_segments"], g["n_nodes"]) == (1, 0)  # a closed loop
    assert g["length"] == pytest.approx(2 * math.pi * (20 + width / 2), rel=0.08)
    assert an.count_clods(img, np.ones_like(img))[0] == 2


def test_diagonal_line_separates_4_connected_clods():
    img = np.eye(40, dtype=bool)
    g = an.skeleton_graph(an.skeletonize(img), spacing=1.0, image=img)
    assert g["length"] == pytest.approx(39 * math.sqrt(2) + 1)
    assert an.count_clods(img, np.ones_like(img))[0] == 2
    small, sizes = an.count_clods(img, np.ones_like(img), min_pixels=1000)
    assert small == 0 and len(sizes) == 0


def test_small_blob_keeps_a_skeleton_pixel():
    img = np.zeros((20, 20), dtype=bool)
    img[5:7, 5:7] = True  # Zhang-Suen alone erases a 2x2 square
    sk = an.skeletonize(img)
    assert sk.sum() == 1
    g = an.skeleton_graph(sk, spacing=1.0, image=img)
    assert (g["n_segments"], g["n_ends"]) == (1, 2)


def test_known_depths(bar):
    # Crack A at i = 50, 6 cells deep; crack B at i = 150-151 through the whole depth.
    idx = cell_index(bar)
    real = ~bar.is_virtual
    m = real & (((idx[:, 0] == 50) & (idx[:, 2] >= bar.nz - 6)) | ((idx[:, 0] >= 150) & (idx[:, 0] <= 151)))
    maps, r = measure(bar, m)
    assert r["crack_depth_max_m"] == pytest.approx(H)
    assert r["crack_depth_mean_m"] == pytest.approx((30 * 6 + 60 * 16) * DX / 90)
    assert maps.depth_profile[50] == pytest.approx(6 * DX)
    assert maps.depth_profile[150] == pytest.approx(H)
    assert maps.depth_profile[49] == 0
    depths = [c["depth_max"] for c in r["transverse_cracks"]]
    assert depths == pytest.approx([6 * DX, H])
    assert maps.side.shape == (250, 16)
    assert maps.side[50].sum() == 6 and maps.side[50, -6:].all()
    assert np.allclose(maps.side_fraction[150], 1.0)
    assert np.allclose(maps.side_fraction[0], 0.0)
    assert np.allclose(maps.top_height[maps.inside], H)


def test_buried_crack_is_not_a_top_crack(bar):
    idx = cell_index(bar)
    m = ~bar.is_virtual & (idx[:, 0] == 100) & (idx[:, 2] < 5)  # opens at the base
    maps, r = measure(bar, m)
    assert r["n_crack_pixels"] == 0 and r["n_clods"] == 1
    assert maps.side[100, :5].all() and not maps.side[100, 5:].any()
    # The second layer counts with top_layers: only a crack one cell below the top.
    m2 = ~bar.is_virtual & (idx[:, 0] == 100) & (idx[:, 2] == bar.nz - 2)
    assert measure(bar, m2)[1]["n_crack_pixels"] == 0
    maps2, r2 = measure(bar, m2, top_layers=2)
    assert r2["n_crack_pixels"] == 30 and r2["n_transverse_cracks"] == 1
    assert r2["crack_depth_max_m"] == pytest.approx(2 * DX)


def test_partial_width_crack_and_min_span(bar):
    idx = cell_index(bar)
    m = ~bar.is_virtual & (idx[:, 0] == 80) & (idx[:, 1] < 15)  # half the width
    _, r = measure(bar, m)
    assert r["n_transverse_cracks"] == 0
    assert r["n_ends"] == 2 and r["n_boundary_ends"] == 1
    _, r = measure(bar, m, measures={"min_span": 0.5})
    assert r["n_transverse_cracks"] == 1
    assert r["transverse_cracks"][0]["span"] == pytest.approx(0.5)


def test_field_inputs(bar):
    idx = cell_index(bar)
    band = (idx[:, 0] == 100) & ~bar.is_virtual
    damage = np.where(band, 1.0, 0.3)
    _, r_float = measure(bar, damage, threshold=0.9)
    counts = band.astype(int) * 2
    _, r_int = measure(bar, counts)  # fracture count > 0
    _, r_bool = measure(bar, band)
    for r in (r_float, r_int, r_bool):
        assert r["n_transverse_cracks"] == 1 and r["n_crack_pixels"] == 30
    maps, _ = measure(bar, damage, threshold=0.9)
    assert np.nanmax(maps.top_value) == 1.0 and np.nanmin(maps.top_value) == pytest.approx(0.3)
    assert an.cracked_mask(np.array([0.0, 0.5, 1.0]), 0.5).tolist() == [False, False, True]


def test_opening(bar):
    idx = cell_index(bar)
    band = (idx[:, 0] == 100) & ~bar.is_virtual
    opening = np.where(band, 2e-4, 0.0)
    opening[band & (idx[:, 1] == 0)] = 5e-4
    _, r = measure(bar, opening, threshold=0.0, opening=opening)
    assert r["max_opening_m"] == pytest.approx(5e-4)
    assert r["mean_opening_m"] == pytest.approx((29 * 2e-4 + 5e-4) / 30)
    _, r = measure(bar, band)
    assert r["mean_opening_m"] is None


def test_irregular_packing_same_answer(bar):
    # Jittered centres and 5 % missing particles, as from a DEM packing.
    rng = np.random.default_rng(7)
    m = transverse(bar, [40, 110, 200], 1)
    pos = bar.positions + rng.normal(0.0, 0.12 * DX, bar.positions.shape)
    keep = ~bar.is_virtual & (rng.random(bar.n_particles) > 0.05)
    maps = an.crack_maps(pos, m, include=keep, spacing=DX, footprint=bar.footprint)
    r = an.crack_measures(maps)
    assert r["n_transverse_cracks"] == 3
    assert (r["n_clods"], r["n_segments"], r["n_junctions"]) == (4, 3, 0)
    assert r["total_crack_length_m"] == pytest.approx(3 * B, rel=0.05)


def test_spacing_inferred_and_footprint_inferred(bar):
    m = transverse(bar, [100], 2)
    real = ~bar.is_virtual
    maps = an.crack_maps(bar.positions, m, include=real)
    assert maps.spacing == pytest.approx(DX)
    assert maps.shape == (250, 30)
    assert maps.inside.all()
    top, inside = an.top_crack_map(bar.positions, m, include=real)
    assert top.sum() == 60 and inside.all()
    side, profile = an.side_crack_map(bar.positions, m, include=real)
    assert side.shape == (250, 16) and profile.max() == pytest.approx(H)


def test_disc_radial_cracks():
    d = disc(thickness=0.008, spacing=0.001)
    p = d.positions
    crack = np.zeros(d.n_particles, dtype=bool)
    for angle in (0.0, 120.0, 240.0):
        u = np.array([math.cos(math.radians(angle)), math.sin(math.radians(angle))])
        along = p[:, :2] @ u
        perp = np.abs(p[:, 0] * u[1] - p[:, 1] * u[0])
        crack |= (along > 0) & (perp < 0.0008)
    maps, r = measure(d, crack)
    assert maps.inside.sum() == d.n_real // d.nz
    assert r["total_area_m2"] == pytest.approx(math.pi * 0.032**2, rel=0.02)
    assert r["bar_axis"] is None
    assert (r["n_junctions"], r["n_segments"], r["n_clods"]) == (1, 3, 3)
    assert r["junction_degrees"] == {"3": 1}
    assert r["n_boundary_ends"] == 3
    assert r["total_crack_length_m"] == pytest.approx(3 * 0.032, rel=0.08)


def test_gap_closing_bridges_broken_cracks(bar):
    idx = cell_index(bar)
    m = transverse(bar, [100], 1) & (idx[:, 1] % 7 != 3)  # gaps every 7 pixels
    _, r = measure(bar, m)
    assert r["n_transverse_cracks"] == 0 and r["n_segments"] > 1
    _, r = measure(bar, m, measures={"close_gaps": 1})
    assert (r["n_transverse_cracks"], r["n_segments"], r["n_clods"]) == (1, 1, 2)


def test_summary_json_roundtrip(bar, tmp_path):
    s = an.summarize(
        bar.positions,
        transverse(bar, [60, 180], 2),
        include=~bar.is_virtual,
        spacing=DX,
        footprint=bar.footprint,
        measures={"min_span": 0.9},
    )
    path = an.save_summary(s, tmp_path / "out" / "summary.json")
    back = an.load_summary(path)
    assert back["n_transverse_cracks"] == 2
    assert back["parameters"]["min_span"] == 0.9
    assert set(back) == set(s)
    text = path.read_text()
    assert "NaN" not in text
    json.loads(text)

    def plain(v):
        if isinstance(v, dict):
            return all(isinstance(k, str) and plain(x) for k, x in v.items())
        if isinstance(v, list):
            return all(plain(x) for x in v)
        return v is None or type(v) in (bool, int, float, str)

    assert plain(run_summary.plain(s))
    odd = an.save_summary(
        {"a": np.float64("nan"), "b": np.int64(3), "c": np.arange(2)}, tmp_path / "odd.json"
    )
    assert an.load_summary(odd) == {"a": None, "b": 3, "c": [0, 1]}


def test_bad_inputs(bar):
    pos = bar.positions
    with pytest.raises(ValueError, match="positions"):
        an.crack_maps(pos[:, :2], np.zeros(len(pos), bool))
    with pytest.raises(ValueError, match="cracked"):
        an.crack_maps(pos, np.zeros(3, bool))
    with pytest.raises(ValueError, match="spacing"):
        an.crack_maps(pos, np.zeros(len(pos), bool), spacing=-1.0)
    with pytest.raises(ValueError, match="spacing"):
        an.crack_maps(pos, np.zeros(len(pos), bool), spacing=1e-7)  # absurd grid
    with pytest.raises(ValueError, match="threshold"):
        an.cracked_mask(np.zeros(3), float("nan"))
    with pytest.raises(ValueError, match="no particles"):
        an.crack_maps(pos, np.zeros(len(pos), bool), include=np.zeros(len(pos), bool))
    maps = an.maps_for_sample(bar, np.zeros(bar.n_particles, bool))
    with pytest.raises(ValueError, match="min_span"):
        an.crack_measures(maps, min_span=0.0)
    with pytest.raises(ValueError, match="bar_axis"):
        an.crack_measures(maps, bar_axis=2)


@pytest.mark.parametrize(
    "pattern, top_layers, cracked, depth_cells",
    [
        # From the top down: C cracked, I intact, . empty (a gap in a packing).
        ("CIC", 1, True, 1),
        ("CCCI", 1, True, 3),
        ("IC", 1, False, 0),
        ("CIC", 2, True, 1),
        ("ICI", 2, True, 2),
        ("ICCI", 2, True, 3),
        ("IIC", 2, False, 0),
        ("C.CI", 1, True, 3),
        ("CCCC", 1, True, 4),
    ],
)
def test_column_depth_rule(pattern, top_layers, cracked, depth_cells):
    dx = 0.001
    pts, flags = [], []
    n = len(pattern)
    for i in range(3):
        for j in range(3):
            for d, ch in enumerate(pattern):
                if ch == "." and (i, j) == (1, 1):
                    continue
                pts.append((i * dx, j * dx, (n - 1 - d + 0.5) * dx))
                flags.append(ch == "C" and (i, j) == (1, 1))
    maps = an.crack_maps(np.array(pts), np.array(flags), spacing=dx, top_layers=top_layers)
    assert bool(maps.top[1, 1]) is cracked
    assert maps.top.sum() == int(cracked)
    assert maps.column_depth[1, 1] == pytest.approx(depth_cells * dx)


def test_crack_along_the_edge(bar):
    # A longitudinal crack on the edge row: its skeleton must stay on the edge.
    idx = cell_index(bar)
    m = ~bar.is_virtual & (idx[:, 1] == 0)
    _, r = measure(bar, m)
    assert r["total_crack_length_m"] == pytest.approx(L)
    assert (r["n_segments"], r["n_boundary_ends"], r["n_junctions"]) == (1, 2, 0)
    assert r["n_clods"] == 1
    assert r["n_transverse_cracks"] == 0


def test_crack_angle_of_a_tilted_band_is_its_slope():
    """A straight band across a bar, advancing 1 pixel along it every 4 pixels across:
    atan(1/4) = 14.04 degrees from transverse; the same band flipped gives -14.04."""
    from hmsph.analysis.measures import crack_angle

    comp = np.zeros((60, 21), dtype=bool)
    for j in range(21):
        comp[20 + j // 4, j] = True
    assert crack_angle(comp, 0) == pytest.approx(math.degrees(math.atan(0.25)), abs=0.5)
    assert crack_angle(comp[::-1], 0) == pytest.approx(-math.degrees(math.atan(0.25)), abs=0.5)
    assert crack_angle(comp.T, 1) == pytest.approx(math.degrees(math.atan(0.25)), abs=0.5)
    straight = np.zeros((60, 21), dtype=bool)
    straight[30, :] = True
    assert crack_angle(straight, 0) == 0.0


def test_orientation_histogram_of_lines_at_known_angles():
    """Long lines at 0, 30 and 90 degrees fall in their bins; lines at 0 and 90 are all
    near a lattice axis, a line at 22.5 degrees is not; a reference angle shifts them."""
    from hmsph.analysis.measures import orientation_histogram

    def line(angle, n=200):
        img = np.zeros((n, n), dtype=bool)
        u = np.array([math.cos(math.radians(angle)), math.sin(math.radians(angle))])
        for t in np.linspace(-80, 80, 2000):
            i, j = np.round(n / 2 + t * u).astype(int)
            img[i, j] = True
        return img

    for angle, expected_bin in ((0, 0), (30, 2), (90, 6)):
        h = orientation_histogram(line(angle))
        assert int(np.argmax(h["counts"])) == expected_bin
    assert orientation_histogram(line(0))["axis_fraction"] == pytest.approx(1.0)
    assert orientation_histogram(line(90))["axis_fraction"] == pytest.approx(1.0)
    assert orientation_histogram(line(22.5))["axis_fraction"] < 0.2
    shifted = orientation_histogram(line(30), reference_deg=30)
    assert int(np.argmax(shifted["counts"])) == 0
