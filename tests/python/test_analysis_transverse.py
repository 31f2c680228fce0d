"""The transverse-crack count (hmsph.analysis.transverse_cracks, rule "oriented") on
synthetic top maps with known answers: cracks across a bar joined by a longitudinal
crack, two-pixel-wide cracks (DEM: a broken bond marks both spheres), kinks, halves
offset at a longitudinal crack, inclined cracks, noise, gaps, a bar along y."""

import numpy as np
import pytest

from hmsph import analysis as an

DX = 0.002
NX, NY = 125, 15  # the 250 x 30 mm bar at 2 mm, as the DEM and SPH runs map it


def maps_from_image(img, dx=DX, depth_layers=2):
    """CrackMaps of a bar whose top map is ``img`` (nx, ny): one particle per pixel in
    each of ``depth_layers`` layers, the cracked pixels cracked through the depth."""
    nx, ny = img.shape
    i, j, k = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(depth_layers), indexing="ij")
    pos = np.stack([(i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx], axis=-1).reshape(-1, 3)
    cracked = np.broadcast_to(img[:, :, None], i.shape).reshape(-1)
    return an.crack_maps(pos, cracked, spacing=dx, footprint=(0.0, nx * dx, 0.0, ny * dx))


def count(img, **kw):
    return an.crack_measures(maps_from_image(img), **kw)


def bar_with(columns, width=2, longitudinal=None, shape=(NX, NY)):
    """Transverse cracks of ``width`` pixels starting at ``columns``, and optionally a
    longitudinal crack on rows ``longitudinal`` (a slice) from column 5 to NX - 5."""
    img = np.zeros(shape, dtype=bool)
    for c in columns:
        img[c : c + width, :] = True
    if longitudinal is not None:
        img[5 : shape[0] - 5, longitudinal] = True
    return img


def centres(columns, width):
    return [DX * (c + 0.5 + (width - 1) / 2) for c in columns]


@pytest.mark.parametrize("k", [1, 2, 5, 15])
@pytest.mark.parametrize("width", [1, 2, 3])
def test_cracks_joined_by_a_longitudinal_crack_count_k(k, width):
    columns = list(np.linspace(10, 110, k).round().astype(int)) if k > 1 else [60]
    img = bar_with(columns, width, longitudinal=slice(7, 9))  # 2 rows: a DEM crack
    r = count(img)
    assert r["n_transverse_cracks"] == k
    assert np.allclose(r["transverse_crack_positions_m"], centres(columns, width), atol=0.3 * DX)
    for c in r["transverse_cracks"]:
        assert c["span"] == 1.0
        assert c["band"][1] - c["band"][0] == pytest.approx((width - 1) * DX)
    if k >= 2:
        assert r["transverse_spacing_mean_m"] == pytest.approx(
            np.mean(np.diff(centres(columns, width))), abs=0.3 * DX
        )
    # The rule before counts connected components: the joined cracks count once.
    old = count(img, transverse_rule="components")
    assert old["n_transverse_cracks"] == 1
    assert old["parameters"]["transverse_rule"] == "components"
    assert r["parameters"]["transverse_rule"] == "oriented"


@pytest.mark.parametrize("width", [1, 2, 3, 4, 6])
def test_a_wide_crack_is_one_crack(width):
    r = count(bar_with([40, 80], width))
    assert r["n_transverse_cracks"] == 2
    assert [c["width"] for c in r["transverse_cracks"]] == pytest.approx([width * DX] * 2)


def test_longitudinal_crack_alone_is_not_transverse():
    for rows in (slice(7, 8), slice(7, 9), slice(6, 10), slice(0, 2)):
        assert count(bar_with([], longitudinal=rows))["n_transverse_cracks"] == 0


def test_two_longitudinal_cracks_and_a_wide_one():
    img = bar_with([20, 50, 90], 2, longitudinal=slice(4, 6))
    img[5:120, 10:12] = True
    assert count(img)["n_transverse_cracks"] == 3
    img = bar_with([20, 50, 90], 2, longitudinal=slice(5, 10))  # 5 rows of 15
    assert count(img)["n_transverse_cracks"] == 3


def test_half_width_cracks_need_a_lower_min_span():
    # Cracks from one side to a longitudinal crack in the middle, alternating sides.
    img = bar_with([30, 70], 2, longitudinal=slice(7, 9))
    img[50:52, :8] = True  # from y = 0 to the longitudinal crack
    img[90:92, 8:] = True  # from the other side
    assert count(img)["n_transverse_cracks"] == 2
    r = count(img, min_span=0.5)
    assert r["n_transverse_cracks"] == 4
    assert [round(c["span"], 3) for c in r["transverse_cracks"]] == [
        1.0,
        round(9 / 15, 3),
        1.0,
        round(8 / 15, 3),
    ]


@pytest.mark.parametrize("shift, n", [(0, 1), (1, 1), (2, 1), (3, 1), (5, 1), (6, 0), (20, 0)])
def test_halves_offset_at_the_longitudinal_crack_are_one_crack(shift, n):
    # The halves of a crack on either side of a longitudinal crack, the lower one
    # ``shift`` columns on: one crack while the gap between them is at most
    # max_offset = 3 columns; then two half cracks, which do not span 0.8 of the width.
    img = bar_with([30, 100], 2, longitudinal=slice(7, 9))
    img[60:62, :7] = True
    img[60 + shift : 62 + shift, 9:] = True
    r = count(img)
    assert r["n_transverse_cracks"] == 2 + n
    assert all(c["span"] == 1.0 for c in r["transverse_cracks"])
    # With a span of 0.4 each half crosses on its own: halves in overlapping columns
    # are one crack, others two.
    assert count(img, min_span=0.4)["n_transverse_cracks"] == 2 + (1 if shift < 2 else 2)


@pytest.mark.parametrize("shift", [1, 2, 3])
def test_kinked_crack_is_one_crack(shift):
    img = np.zeros((NX, NY), dtype=bool)
    img[60:62, :8] = True
    img[60 + shift : 62 + shift, 8:] = True
    img[60 : 62 + shift, 7] = True  # the kink row
    r = count(img)
    assert r["n_transverse_cracks"] == 1


@pytest.mark.parametrize("slope", [0.3, 0.7, 1.0])
@pytest.mark.parametrize("width", [1, 2])
def test_inclined_crack_counts(slope, width):
    img = np.zeros((NX, 30), dtype=bool)
    for j in range(30):
        i0 = int(round(40 + slope * j))
        img[i0 : i0 + width, j] = True
    img[5:120, 14:16] = True  # and a longitudinal crack through it
    assert count(img)["n_transverse_cracks"] == 1


def test_close_cracks_stay_apart():
    # Two-pixel cracks with one intact column between them, joined by a longitudinal crack.
    img = bar_with([60, 63], 2, longitudinal=slice(7, 9))
    assert count(img)["n_transverse_cracks"] == 2
    img = bar_with([60, 62], 2, longitudinal=slice(7, 9))  # touching: one 4-pixel crack
    assert count(img)["n_transverse_cracks"] == 1


def test_noise_neither_adds_nor_merges():
    rng = np.random.default_rng(3)
    columns = [12, 20, 28, 37, 45, 52, 61, 69, 77, 86, 94, 103, 111]
    img = bar_with(columns, 2, longitudinal=slice(7, 9))
    noise = rng.random(img.shape) < 0.08  # isolated broken bonds everywhere
    r = count(img | noise)
    assert r["n_transverse_cracks"] == len(columns)
    assert np.allclose(r["transverse_crack_positions_m"], centres(columns, 2), atol=0.6 * DX)


def test_a_row_of_isolated_pixels_is_not_a_crack():
    img = np.zeros((NX, 30), dtype=bool)
    img[60, :] = True
    img[60, 3::7] = False  # gaps every 7 rows: no path across
    assert count(img)["n_transverse_cracks"] == 0
    img[5:120, 14:16] = True  # a longitudinal crack does not bridge the gaps
    assert count(img)["n_transverse_cracks"] == 0
    assert count(img, close_gaps=1)["n_transverse_cracks"] == 1


def test_bar_along_y_same_answer():
    img = bar_with([20, 50, 90], 2, longitudinal=slice(7, 9))
    r = count(img.T.copy())
    assert r["bar_axis"] == 1
    assert r["n_transverse_cracks"] == 3


def test_bad_rule():
    maps = maps_from_image(bar_with([20], 2))
    with pytest.raises(ValueError, match="transverse_rule"):
        an.crack_measures(maps, transverse_rule="peaks")
    with pytest.raises(ValueError, match="rule"):
        an.transverse_cracks(maps, rule="peaks")


@pytest.mark.parametrize("bridge_rows, n", [(2, 2), (6, 2), (11, 2), (12, 1), (15, 1)])
def test_cracks_joined_by_a_blob_are_apart_while_a_column_between_is_not_cracked_across(bridge_rows, n):
    # Cracks at columns 60-61 and 64-65 joined by a block of cracked pixels in the
    # columns between (62-63) over ``bridge_rows`` rows: two cracks while those
    # columns are cracked over less than min_span (0.8 x 15 = 12 rows).
    img = bar_with([30, 60, 64, 100], 2, longitudinal=slice(7, 9))
    img[62:64, 2 : 2 + bridge_rows] = True
    r = count(img)
    assert r["n_transverse_cracks"] == 2 + n
    if n == 2:
        assert np.allclose(r["transverse_crack_positions_m"][1:3], centres([60, 64], 2), atol=0.5 * DX)
