"""hmsph.runs without YADE: option checks, the sample and material a run would build,
the command line's units, and re-measuring a finished run from its files."""
import json
import subprocess
import sys

import numpy as np
import pytest

import hmsph.runs as runs
from hmsph import samples


def test_import_does_not_load_yade():
    code = "import sys, hmsph.runs; print('yade' in sys.modules)"
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env={"PYTHONPATH": str(runs.__file__).rsplit("/hmsph/", 1)[0]},
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"


def test_default_bar_setup():
    s = runs.prepare("bar")
    assert s.sample.n_real == 125 * 15 * 4
    assert s.sample.n_virtual == 131 * 21 * 3
    assert s.material.density == pytest.approx(4 * s.base_material.density)
    assert s.base_material.young == pytest.approx(0.3341e6, rel=1e-3)
    # dt = C h / c_p; mass scaling x4 doubles it
    assert s.dt_estimate == pytest.approx(0.3 * 1.3 * 0.002 / s.material.p_wave_speed)
    assert 12600 < s.steps_estimate < 14400  # the 1.2 s ramp at dt ~ 9.1e-5 s
    assert s.shrinkage_top == s.shrinkage_bottom == -0.05
    assert s.opts["out"].endswith("werribee-h8-dx2")


def test_default_disc_setup():
    s = runs.prepare("disc")
    assert s.sample.kind == "disc"
    assert (s.shrinkage_top, s.shrinkage_bottom) == (-0.02, -0.01)
    assert s.z_bottom == pytest.approx(0.001)
    assert s.z_top == pytest.approx(0.007)
    assert s.base_material.young == 4e6
    assert s.opts["shrinkage_form"] == "stress"  # the paper's shrinkage stress; the bars' eigenstrain
    assert runs.prepare("bar").opts["shrinkage_form"] == "eigenstrain"


@pytest.mark.parametrize(
    "kind, opts, name",
    [
        ("bar", {"spacing": 0.009}, "spacing"),
        ("bar", {"width": -0.03}, "width"),
        ("bar", {"gwc": 120}, "gwc"),
        ("bar", {"hold": -1.0}, "hold"),
        ("bar", {"courant": 1.5}, "courant"),
        ("bar", {"crack_threshold": 1.0}, "crack_threshold"),
        ("bar", {"vtk_every": -1}, "vtk_every"),
        ("bar", {"nonsense": 1}, "nonsense"),
        ("disc", {"bottom_shrinkage": 0.0}, "bottom_shrinkage"),
        ("disc", {"thickness": float("inf")}, "thickness"),
        ("disc", {"shrinkage_form": "pressure"}, "shrinkage_form"),
        ("bar", {"strength_scatter": 0.001}, "strength_scatter"),
        ("bar", {"correlation_length": -0.001}, "correlation_length"),
        ("bar", {"seed": -1}, "seed"),
        ("bar", {"lattice_angle": float("nan")}, "lattice_angle"),
        ("bar", {"wall_shear": -0.5}, "wall_shear"),
        ("bar", {"drying": "yes"}, "drying"),
        ("bar", {"drying_hours": 0.0}, "drying_hours"),
        ("bar", {"evaporation_flux": -1e-5}, "evaporation_flux"),
        ("bar", {"drying": True, "evaporation_flux": 0.0}, "evaporation_flux"),
        ("disc", {"diffusivity": -1e-8}, "diffusivity"),
        ("bar", {"crack_drying": 1.5}, "crack_drying"),
        ("cube", {}, "kind"),
    ],
)
def test_bad_options(kind, opts, name):
    with pytest.raises(ValueError, match=name):
        runs.prepare(kind, opts)


def test_the_strength_field_is_drawn_once_after_the_thread_restart_and_is_prepares_field(monkeypatch):
    """main() checks the options before YADE restarts itself for more threads, then draws
    the strength field once, after the restart point: the field prepare() draws."""
    from hmsph import materials

    calls = []
    real_field = materials.strength_field

    def counting_field(*args, **kwargs):
        calls.append(1)
        return real_field(*args, **kwargs)

    class Built(Exception):
        pass

    def fake_build(setup, background):
        raise Built(setup)

    seen_at_restart = []
    monkeypatch.setattr(materials, "strength_field", counting_field)
    monkeypatch.setattr(runs.threads, "ensure", lambda n: seen_at_restart.append(len(calls)) or True)
    monkeypatch.setattr(runs, "build", fake_build)
    argv = ["--length", "40", "--seed", "5", "--threads", "2"]
    with pytest.raises(Built) as e:
        runs.main("bar", argv)
    assert seen_at_restart == [0]  # nothing drawn before the restart point
    assert len(calls) == 1
    drawn = e.value.args[0].strength
    expected = runs.prepare("bar", runs.parse_options("bar", argv)).strength
    assert drawn is not None and drawn.shape == (20 * 15 * 4,)
    assert drawn.tobytes() == expected.tobytes()
    # without scatter nothing is drawn, and the setup says so
    s = runs.prepare("bar", {"strength_scatter": 0.0}, draw_strength=False)
    assert runs.with_strength(s).strength is None
    s = runs.prepare("bar", {"length": 0.04}, draw_strength=False)
    assert s.strength is None and runs.with_strength(s).strength.std() > 0.05


def test_a_bar_thicker_than_the_rate_converged_one_gets_a_note_naming_its_ramp():
    def note(kind, **opts):
        opts = dict(opts, length=0.04) if kind == "bar" else opts
        return runs.prepare(kind, opts, draw_strength=False).rate_note()

    assert note("bar") is None  # the 8 mm bar, converged at the default ramp
    assert note("bar", thickness=0.008 * (1 + 1e-12)) is None  # 8 mm, rounded
    assert note("bar", thickness=0.0081) is not None
    assert note("disc") is None
    assert note("bar", thickness=0.016, drying=True, evaporation_flux=1e-4) is None  # no ramp
    text = note("bar", thickness=0.012, duration=2.0)
    assert text.startswith("note: a bar thicker than 8 mm") and "ramp is 2 s (--duration)" in text
    assert "ramp is 1.2 s" in note("bar", thickness=0.016)
    assert "fell at each doubling of the ramp up to 2.4 s, as it slid further" in text
    assert "With --wall-shear 0.5" in text
    assert note("bar", thickness=0.016, wall_shear=0.5) is None  # held by the broken base: no slide


def test_command_line_mm_to_si():
    o = runs.parse_options("disc", ["--diameter", "32", "--thickness", "4", "--top-shrinkage", "-0.03"])
    assert o["diameter"] == pytest.approx(0.032)
    assert o["thickness"] == pytest.approx(0.004)
    assert o["top_shrinkage"] == -0.03
    assert o["bottom_shrinkage"] == -0.01
    assert set(o) == set(runs.DEFAULTS["disc"])


def test_cracked_rule():
    f = {"maxDamage": np.array([0.0, 0.1, 0.3, 1.0, 0.05]), "fullFractures": np.array([0, 0, 0, 1, 2])}
    assert runs.cracked(f, 0.2).tolist() == [False, False, True, True, True]
    assert runs.cracked(f, 0.0).tolist() == [False, True, True, True, True]


def test_reanalyse_from_files(tmp_path):
    # A bar of 10 x 3 x 2 particles with a fully fractured column pair at x = 5, 6 and
    # a damaged (D = 0.3) column at x = 2: the threshold decides whether it counts.
    bar = samples.werribee_bar(0.02, 0.006, 0.004, 0.002)
    ref = bar.real_positions
    i = np.round((ref[:, 0] - 0.001) / 0.002).astype(int)
    maxd = np.where(np.isin(i, [5]), 1.0, np.where(i == 2, 0.3, 0.0))
    full = (i == 5).astype(int)
    np.savez(
        tmp_path / "fields.npz", refPos=ref, maxDamage=maxd, fullFractures=full, opening=np.zeros(len(ref))
    )
    summ = {
        "sample": dict(bar.summary(), footprint_m=list(bar.footprint)),
        "final_shrinkage": -0.05,
        "parameters": {"crack_threshold": 0.2},
        "sph": {},
        "measures": {},
    }
    (tmp_path / "summary.json").write_text(json.dumps(summ))
    s = runs.reanalyse(tmp_path, 0.2)
    assert s["measures"]["n_transverse_cracks"] == 2
    s = runs.reanalyse(tmp_path, 0.5)
    assert s["measures"]["n_transverse_cracks"] == 1
    assert json.loads((tmp_path / "summary.json").read_text())["parameters"]["crack_threshold"] == 0.5
    assert (tmp_path / "sph_crack_maps.png").is_file()


def test_column_crack_depth_counts_the_cracked_run_from_the_top():
    import numpy as np

    from hmsph import samples

    s = samples.werribee_bar(0.01, 0.006, 0.008, 0.002)  # 5 x 3 x 4 real particles
    pos = s.real_positions
    cracked = np.zeros(len(pos), dtype=bool)
    assert runs.column_crack_depth(s, cracked) == 0.0
    col = np.isclose(pos[:, 0], 0.005) & np.isclose(pos[:, 1], 0.003)
    z = pos[:, 2]
    cracked[col & (z > 0.004)] = True  # the top two particles of one column
    assert runs.column_crack_depth(s, cracked) == pytest.approx(0.004)
    cracked[col & np.isclose(z, 0.001)] = True  # below a gap: not counted
    assert runs.column_crack_depth(s, cracked) == pytest.approx(0.004)
    cracked[col] = True
    assert runs.column_crack_depth(s, cracked) == pytest.approx(0.008)
    buried = np.zeros(len(pos), dtype=bool)
    buried[np.isclose(z, 0.003)] = True  # cracked inside, not at the top
    assert runs.column_crack_depth(s, buried) == 0.0
