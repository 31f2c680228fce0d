"""PNG figures: written, of the requested pixel size, and not blank."""

import numpy as np
import pytest
from matplotlib.image import imread

from hmsph import analysis as an
from hmsph import plots
from hmsph.samples import disc, werribee_bar


@pytest.fixture(scope="module")
def bar_maps():
    bar = werribee_bar(spacing=0.001)
    x = bar.positions[:, 0]
    damage = np.where((np.abs(x - 0.1005) < 0.0006) & ~bar.is_virtual, 1.0, 0.1)
    return an.maps_for_sample(bar, damage, threshold=0.9)


@pytest.fixture(scope="module")
def disc_maps():
    d = disc(thickness=0.004, spacing=0.001)
    crack = np.abs(d.positions[:, 1]) < 0.0006
    return an.maps_for_sample(d, crack)


def check_png(path, width, height):
    assert path.exists() and path.stat().st_size > 0
    img = imread(path)
    assert img.shape[:2] == (height, width)
    rgb = img[..., :3]
    assert rgb.std() > 0.05  # not blank
    assert (rgb.min(axis=-1) < 0.1).any()  # the black crack pixels are drawn


def test_crack_maps_png(bar_maps, tmp_path):
    path = plots.save_crack_maps(bar_maps, tmp_path / "figs" / "bar.png", title="bar", figsize=(8, 4), dpi=50)
    check_png(path, 400, 200)


def test_disc_png_side_by_side(disc_maps, tmp_path):
    path = plots.save_crack_maps(disc_maps, tmp_path / "disc.png", figsize=(6, 3), dpi=80)
    check_png(path, 480, 240)


@pytest.mark.parametrize("layout", ["auto", "rows", "columns"])
def test_comparison_png(bar_maps, disc_maps, tmp_path, layout):
    path = plots.save_comparison(
        bar_maps,
        bar_maps,
        tmp_path / f"cmp_{layout}.png",
        labels=("DEM", "SPH"),
        figsize=(10, 6),
        dpi=40,
        layout=layout,
        title="DEM vs SPH",
    )
    check_png(path, 400, 240)
    path = plots.save_comparison(disc_maps, disc_maps, tmp_path / "cmp_disc.png", figsize=(5, 5), dpi=40)
    check_png(path, 200, 200)


def test_bad_layout(bar_maps, tmp_path):
    with pytest.raises(ValueError, match="layout"):
        plots.save_comparison(bar_maps, bar_maps, tmp_path / "x.png", layout="diagonal")


def test_draw_on_existing_axes(bar_maps):
    from matplotlib.figure import Figure

    fig = Figure()
    ax1, ax2 = fig.subplots(2, 1)
    plots.draw_top(ax1, bar_maps)
    plots.draw_side(ax2, bar_maps, mark_cracks=True)
    assert len(ax1.images) == 2 and len(ax2.images) == 2
