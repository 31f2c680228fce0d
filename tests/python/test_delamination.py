"""hmsph.analysis.delamination on a synthetic disc of known fields."""

import numpy as np
import pytest

from hmsph.analysis import delamination as dl

SIG_T = 4000.0


def disc(layers=3, radius=0.03, dx=0.002):
    """A square lattice cut to a disc, `layers` high; returns the reference positions
    and their radius."""
    m = int(round(radius / dx))
    g = dx * np.arange(-m, m + 1)  # symmetric about 0: the mean is the axis
    x, y = np.meshgrid(g, g)
    keep = np.hypot(x, y) <= radius + 1e-12
    xy = np.c_[x[keep], y[keep]] + [0.1, 0.2]  # off the origin: radii from the disc's axis
    ref = np.vstack([np.c_[xy, np.full(len(xy), 0.001 + k * dx)] for k in range(layers)])
    return ref, np.hypot(ref[:, 0] - 0.1, ref[:, 1] - 0.2)


def test_layers_groups_heights_within_the_tolerance():
    heights, index = dl.layers(np.array([0.003, 0.001, 0.0010000001, 0.002]))
    np.testing.assert_allclose(heights, [0.001, 0.002, 0.003])
    assert index.tolist() == [2, 0, 0, 1]


def test_frame_measures_reads_the_stresses_damage_and_fractures_where_they_were_put():
    ref, r = disc()
    n, rmax = len(ref), r.max()
    z = ref[:, 2]
    top, bottom = z == z.max(), z == z.min()
    stress = np.zeros((n, 3, 3))
    # in-plane: 0.6 sig_t (sxx) and 0.2 sig_t (syy) at the top, 0.3 / 0.3 at the bottom
    stress[top, 0, 0], stress[top, 1, 1] = 0.6 * SIG_T, 0.2 * SIG_T
    stress[bottom, 0, 0] = stress[bottom, 1, 1] = 0.3 * SIG_T
    # a radial shear of 0.7 sig_t on the bottom: s_xz, s_yz = 0.7 sig_t e_r
    er = (ref[:, :2] - [0.1, 0.2]) / np.maximum(r, 1e-30)[:, None]
    stress[bottom, 0, 2] = stress[bottom, 2, 0] = 0.7 * SIG_T * er[bottom, 0]
    stress[bottom, 1, 2] = stress[bottom, 2, 1] = 0.7 * SIG_T * er[bottom, 1]
    damage = np.zeros(n)
    rim = bottom & (r > 0.79 * rmax)  # beyond 0.8 R, with a margin for round-off
    damage[rim] = 0.1  # the whole rim of the bottom layer damaged, below the crack rule
    fractures = np.zeros(n, int)
    fractures[bottom & (r <= 0.4 * rmax)] = 1  # its centre fully fractured
    damage[top & (r <= 0.25 * rmax)] = 0.5  # the top cracked within R / 4
    m = dl.frame_measures(ref, stress, damage, fractures, SIG_T)
    assert m["top_centre_stress"] == pytest.approx(0.4)
    assert m["bottom_centre_stress"] == pytest.approx(0.3)
    assert m["bottom_damaged_rim"] == pytest.approx(1.0)
    assert m["bottom_damaged_centre"] == pytest.approx(0.0)  # fractured there, but never damaged
    assert m["rim_shear"] == pytest.approx(0.7)
    assert m["top_cracked"] == pytest.approx((top & (r <= 0.25 * rmax)).sum() / top.sum())
    share = (bottom & (r <= 0.4 * rmax)).sum() / bottom.sum()
    assert m["layer_fully_fractured"] == pytest.approx([share, 0.0, 0.0])


def test_frame_measures_names_what_is_wrong():
    ref, _ = disc(layers=2)
    n = len(ref)
    with pytest.raises(ValueError, match="tensile_strength"):
        dl.frame_measures(ref, np.zeros((n, 3, 3)), np.zeros(n), np.zeros(n), 0)
    with pytest.raises(ValueError, match="same"):
        dl.frame_measures(ref, np.zeros((n - 1, 3, 3)), np.zeros(n), np.zeros(n), SIG_T)


def frame(top, rim, centre, shrinkage, cracked=0.0):
    return {
        "top_centre_stress": top,
        "bottom_damaged_rim": rim,
        "bottom_damaged_centre": centre,
        "shrinkage": shrinkage,
        "top_cracked": cracked,
        "layer_fully_fractured": [0.5, 0.0],
    }


def test_history_finds_the_peak_and_whether_the_rim_gave_way_first():
    frames = [
        frame(0.2, 0.0, 0.0, -0.001),
        frame(0.5, 0.6, 0.1, -0.002),
        frame(0.6, 1.0, 0.4, -0.003),
        frame(0.3, 1.0, 0.9, -0.004, cracked=0.01),
    ]
    h = dl.history(frames)
    assert h["peak_top_centre_stress"] == pytest.approx(0.6)
    assert h["shrinkage_at_peak"] == pytest.approx(-0.003)
    assert h["final_top_centre_stress"] == pytest.approx(0.3)
    assert (h["rim_frame"], h["centre_frame"], h["rim_first"]) == (1, 3, True)
    assert h["final_top_cracked"] == pytest.approx(0.01)
    # the centre first: not rim_first
    frames[1]["bottom_damaged_centre"] = 0.7
    frames[1]["bottom_damaged_rim"] = 0.2
    h = dl.history(frames)
    assert (h["rim_frame"], h["centre_frame"], h["rim_first"]) == (2, 1, False)
    with pytest.raises(ValueError):
        dl.history([])


def test_the_script_s_statements_pass_on_the_measured_pattern_and_fail_when_the_top_cracks():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "scripts" / "disc_delamination.py"
    spec = importlib.util.spec_from_file_location("disc_delamination", path)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)

    def case(peak, final, cracked, layers, rim=1, centre=3):
        return {
            "history": {
                "peak_top_centre_stress": peak,
                "shrinkage_at_peak": -0.0072,
                "final_top_centre_stress": final,
                "rim_frame": rim,
                "centre_frame": centre,
                "rim_first": rim < centre,
                "final_top_cracked": cracked,
                "final_layer_fully_fractured": layers,
            }
        }

    res = {
        "bonded": case(0.57, 0.10, 0.0, [0.83, 0, 0, 0]),
        "strong-bottom": case(0.87, 0.49, 0.0, [0, 0.42, 0.59, 0]),
    }
    assert all(ok for _, ok, _ in script.statements(res))
    res["bonded"] = case(1.19, 1.02, 0.16, [0.53, 0, 0, 0])  # the 8 mm disc: its top cracks
    failed = [text for text, ok, _ in script.statements(res) if not ok]
    assert failed == [
        "bonded: the top's centre peaks below the tensile strength",
        "bonded: the top's centre relaxes to at most half its peak",
        "bonded: the top does not crack",
        "strong-bottom: the top's centre peaks higher than bonded, below the strength",
    ]


def bar(length=0.25, layers=4, dx=0.002):
    """A bar's lattice (x along the bar, 3 particles across), `layers` high."""
    x = dx * (0.5 + np.arange(int(round(length / dx))))
    g = np.array([[xi, y, 0.001 + k * dx] for k in range(layers) for y in (0.0, dx, 2 * dx) for xi in x])
    return g


def test_contraction_is_the_top_layers_shortening_over_its_free_shrinkage():
    ref = bar()
    shrinkage = np.full(len(ref), -0.05)
    eps = -0.05 / 3
    pos = ref.copy()
    # the top shortens by 0.3 of its free shrinkage about a point off its middle (a
    # rigid shift on top), the layers below by less: only the top counts
    top = ref[:, 2] == ref[:, 2].max()
    pos[top, 0] += 0.3 * eps * (ref[top, 0] - 0.07) + 1e-4
    pos[~top, 0] += 0.1 * eps * (ref[~top, 0] - 0.125)
    pos[:, 2] += 1e-5  # vertical motion does not count
    assert dl.contraction(ref, pos, shrinkage) == pytest.approx(0.3, rel=1e-12)
    # each layer below: 0.1; the layer counted from the bottom or from the top
    for layer in (0, 1, 2, -2, -4):
        assert dl.contraction(ref, pos, shrinkage, layer=layer) == pytest.approx(0.1, rel=1e-12)
    assert dl.contraction(ref, pos, shrinkage, layer=3) == pytest.approx(0.3, rel=1e-12)


def test_contraction_of_a_bar_in_pieces_that_keep_their_ends_is_one_over_their_number_squared():
    # four pieces of equal length, each shrinking freely about its own middle: the bar
    # keeps its length, and the least-squares slope of the sawtooth is eps / 4^2
    ref = bar(length=0.2, dx=0.0005)
    shrinkage = np.full(len(ref), -0.06)
    eps = -0.02
    piece = np.floor(ref[:, 0] / 0.05)
    pos = ref.copy()
    pos[:, 0] += eps * (ref[:, 0] - 0.05 * (piece + 0.5))
    # within the discretisation of 100 particles per piece
    assert dl.contraction(ref, pos, shrinkage) == pytest.approx(1 / 16, rel=1e-3)
    # a free bar: 1
    free = ref.copy()
    free[:, 0] += eps * (ref[:, 0] - 0.1)
    assert dl.contraction(ref, free, shrinkage) == pytest.approx(1.0, rel=1e-12)


def test_contraction_names_what_is_wrong():
    ref = bar(layers=2)
    shrinkage = np.full(len(ref), -0.05)
    with pytest.raises(ValueError, match="mean shrinkage must be negative"):
        dl.contraction(ref, ref, np.zeros(len(ref)))
    with pytest.raises(ValueError, match="ref and pos"):
        dl.contraction(ref, ref[:-1], shrinkage)
    with pytest.raises(ValueError, match="axis"):
        dl.contraction(ref, ref, shrinkage, axis=3)
    with pytest.raises(ValueError, match="no extent"):
        dl.contraction(ref, ref, shrinkage, axis=2)
    with pytest.raises(ValueError, match="layer must be an index among the bar's 2 layers"):
        dl.contraction(ref, ref, shrinkage, layer=2)


def test_fields_contraction_leaves_the_virtual_particles_out():
    # two real layers on a virtual one that moves: only the real ones count
    x = 0.002 * np.arange(10)
    ref = np.array([[xi, 0.0, z] for z in (-0.002, 0.0, 0.002) for xi in x])
    virtual = ref[:, 2] < -0.001
    pos = ref.copy()
    pos[virtual, 0] *= 0.5  # would read as far more than free shrinkage
    top = ref[:, 2] > 0.001
    pos[top, 0] -= 0.5 * 0.02 * (ref[top, 0] - x.mean())
    fields = {"refPos": ref, "pos": pos, "shrinkage": np.where(virtual, 0.0, -0.06), "isBoundary": virtual}
    assert dl.fields_contraction(fields) == pytest.approx(0.5, rel=1e-12)
    assert dl.fields_contraction(fields, layer=0) == pytest.approx(0.0, abs=1e-15)
