"""hmsph.runs end to end on tiny samples, and scripts/werribee.py through YADE's command
line: valid VTK files, PNGs, summary.json in the schema shared with the DEM script,
and clear errors on bad input."""
import json
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from sph_cases import TINY_BAR
from yade_command import yade_command
from yade import O

import hmsph.runs as runs
from hmsph.framework import summary

ROOT = Path(__file__).resolve().parents[2]

TINY_DISC = dict(
    diameter=0.012, thickness=0.004, spacing=0.002, duration=0.004, vtk_frames=2, progress_period=1000.0
)

SCHEMA = {
    "model": str,
    "sample": dict,
    "particles": int,
    "fixed_particles": int,
    "interactions": int,
    "time_steps": int,
    "dt_s": float,
    "simulated_time_s": float,
    "wall_time_s": float,
    "peak_memory_mb": float,
    "first_crack_shrinkage": (float, type(None)),
    "final_shrinkage": float,
    "full_fractures": int,
    "measures": dict,
    "parameters": dict,
}
VTK_ARRAYS = {
    "id",
    "damage",
    "maxDamage",
    "fullFractures",
    "crackOpening",
    "stress",
    "displacement",
    "shrinkage",
}


def check_schema(summ):
    for key, types in SCHEMA.items():
        assert key in summ, key
        assert isinstance(summ[key], types), (key, type(summ[key]))
        assert not isinstance(summ[key], bool), key
    assert summ["model"] == "SPH"
    assert summary.problems(summ) == []  # the framework's schema, the same keys
    for key in ("dims_m", "spacing_m"):
        assert key in summ["sample"]
    for key in (
        "crack_intensity_factor",
        "n_segments",
        "n_clods",
        "total_crack_length_m",
        "n_transverse_cracks",
    ):
        assert key in summ["measures"]


def check_vtk(out, n_points, prefix="sph-"):
    import vtk

    files = sorted(out.glob(prefix + "*.vtu"))
    assert len(files) >= 2
    pvd = ET.parse(out / (prefix + "series.pvd")).getroot()
    listed = [d.get("file") for d in pvd.iter("DataSet")]
    assert listed and all((out / f).is_file() for f in listed)
    for f in (files[0], files[-1]):
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(str(f))
        reader.Update()
        grid = reader.GetOutput()
        assert grid.GetNumberOfPoints() == n_points
        pd = grid.GetPointData()
        names = {pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())}
        assert VTK_ARRAYS <= names, VTK_ARRAYS - names
        assert pd.GetArray("stress").GetNumberOfComponents() == 9
    return files


def check_png(path, size):
    import matplotlib.image as mpimg

    img = mpimg.imread(str(path))
    assert img.shape[:2] == size
    rgb = img[..., :3].reshape(-1, 3)
    assert len(np.unique(np.round(rgb, 2), axis=0)) > 10  # not blank
    assert (rgb.min(axis=1) < 0.5).mean() > 0.01  # something dark is drawn


def test_tiny_bar_end_to_end(tmp_path):
    out = tmp_path / "bar"
    summ = runs.run("bar", dict(TINY_BAR, out=str(out), threads=1), progress=None)
    check_schema(summ)
    assert summ["particles"] == 12 * 4 * 3
    assert summ["fixed_particles"] == 18 * 10 * 3
    assert summ["time_steps"] > 100
    assert summ["simulated_time_s"] == pytest.approx(0.025, abs=3 * summ["dt_s"])
    assert summ["final_shrinkage"] == pytest.approx(-0.05)
    # the first crack comes near the restrained-shrinkage estimate 3 sig_t (1 - nu)/E
    theory = -summ["parameters"]["first_crack_strain_theory"]
    assert summ["first_crack_shrinkage"] is not None
    assert theory * 3.0 < summ["first_crack_shrinkage"] < theory * 0.3
    assert summ["parameters"]["density_scale"] == runs.DEFAULTS["bar"]["density_scale"]
    assert "mass_scaling" in summ["parameters"]
    # the file is the returned summary
    assert json.loads((out / "summary.json").read_text()) == json.loads(json.dumps(summ))
    check_vtk(out, summ["particles"])
    check_png(out / "sph_crack_maps.png", (400, 1000))
    f = np.load(out / "fields.npz")
    assert f["refPos"].shape == (summ["particles"], 3)
    assert np.all(np.isfinite(f["maxDamage"]))
    assert summ["sph"]["cracked_particles_any_damage"] > 0
    # the history's resident memory: a YADE process (> 100 MB), never above the peak
    cols = summ["sph"]["history_columns"]
    rss = np.array(summ["sph"]["history"])[:, cols.index("resident_mb")]
    assert len(rss) > 50 and np.all(rss > 100) and np.all(rss <= summ["peak_memory_mb"] + 1)


def test_wall_shear_option_puts_the_engine_last_before_newton_and_reports_it(tmp_path):
    plain = runs.run("bar", dict(TINY_BAR, out=str(tmp_path / "plain"), threads=1), progress=None)
    assert plain["sph"]["wall_shear"] is None
    summ = runs.run(
        "bar", dict(TINY_BAR, out=str(tmp_path / "held"), threads=1, wall_shear=0.5), progress=None
    )
    names = [type(e).__name__ for e in O.engines]
    assert names[-2:] == ["SphWallShearEngine", "NewtonIntegrator"]
    ws = summ["sph"]["wall_shear"]
    assert summ["parameters"]["wall_shear"] == ws["residual_shear"] == 0.5
    # the tiny bar's bottom layer breaks from the base: its broken soil is held and slips
    assert ws["wall_particles"] >= 12 * 4 and 0 < ws["detached"] <= ws["wall_particles"]
    assert ws["dissipated_J"] > 0 and ws["max_slip_m"] > 0
    a = np.load(tmp_path / "plain" / "fields.npz")["pos"]
    b = np.load(tmp_path / "held" / "fields.npz")["pos"]
    assert np.abs(a - b).max() > 1e-7


def test_tiny_bar_dried_from_the_top(tmp_path):
    """--drying: the water leaves through the top at the flux asked for, the top ends drier
    than the bottom, the shrinkage follows the water content, and the summary, the fields
    and the VTK frames carry the water content."""
    out = tmp_path / "dry"
    opts = dict(TINY_BAR, out=str(out), threads=1, drying=True, drying_hours=2.0, crack_drying=0.0)
    summ = runs.run("bar", opts, progress=None)
    check_schema(summ)
    d = summ["drying"]
    assert d["drying_time_h"] == pytest.approx(2.0, rel=0.02)
    area = 0.024 * 0.008
    assert d["drying_surface_m2"] == pytest.approx(area, rel=1e-9)
    # no crack faces dry (crack_drying 0): flux x top area x drying time
    assert d["evaporated_kg"] == pytest.approx(2.3e-5 * area * d["drying_time_h"] * 3600, rel=1e-6)
    solids = summ["particles"] * d["shrinkage_law"]["coefficient"] * 1000 * 0.002**3
    assert d["final_mean_gwc_pct"] == pytest.approx(80 - 100 * d["evaporated_kg"] / solids, rel=1e-9)
    assert d["final_top_gwc_pct"] < d["final_mean_gwc_pct"] < d["final_bottom_gwc_pct"] < 80
    assert summ["final_shrinkage"] == pytest.approx(
        d["shrinkage_law"]["coefficient"] * (d["final_mean_gwc_pct"] - 80) / 100, rel=0.01
    )
    if summ["first_crack_shrinkage"] is not None:
        assert 80 > d["first_crack_gwc_pct"] > d["final_mean_gwc_pct"]
        assert 0 < d["first_crack_drying_time_h"] < 2.0
    assert summ["sph"]["history_columns"][-3:] == ["mean_gwc_pct", "drying_time_h", "crack_depth_mm"]
    assert summ["parameters"]["sph_material"]["waterDependence"] is True  # Werribee clay's laws
    history = np.array(summ["sph"]["history"])
    gwc, hours, depth = history[:, -3], history[:, -2], history[:, -1]
    assert np.all(np.diff(gwc) <= 0) and np.all(np.diff(hours) >= 0) and hours[-1] > hours[0]  # drying
    assert 0 <= depth.max() <= 6.0 and d["final_crack_depth_mm"] == pytest.approx(depth[-1])
    check_png(out / "drying.png", (400, 1000))
    f = np.load(out / "fields.npz")
    assert f["waterContent"].shape == (summ["particles"],)
    assert 100 * f["waterContent"].mean() == pytest.approx(d["final_mean_gwc_pct"], rel=1e-9)
    frames = sorted(out.glob("sph-*.vtu"))
    assert "waterContent" in frames[-1].read_text()


def test_tiny_disc_dried_from_the_top(tmp_path):
    """scripts/disc.py --drying: the disc's top evaporates at the flux asked for; the disc
    material keeps its properties (it has no water-content laws)."""
    out = tmp_path / "dry-disc"
    opts = dict(TINY_DISC, out=str(out), threads=1, drying=True, drying_hours=1.0, crack_drying=0.0)
    summ = runs.run("disc", opts, progress=None)
    d = summ["drying"]
    assert d["drying_surface_m2"] > 0
    expected = 2.3e-5 * d["drying_surface_m2"] * d["drying_time_h"] * 3600
    assert d["evaporated_kg"] == pytest.approx(expected, rel=1e-6)
    assert d["final_top_gwc_pct"] < d["final_bottom_gwc_pct"] < 80
    assert summ["parameters"]["sph_material"]["waterDependence"] is False
    assert (out / "drying.png").is_file()


def test_the_same_seed_gives_the_same_run_and_another_seed_another(tmp_path):
    """The strength field (the runs' default: Weibull, CoV 0.1, 4 mm) drawn from the seed:
    two runs with seed 1 end bit for bit alike, one with seed 2 does not; the field has
    the asked mean and scatter within the sampling error of 144 particles."""
    ends = {}
    for name, seed in (("a", 1), ("b", 1), ("c", 2)):
        out = tmp_path / name
        runs.run("bar", dict(TINY_BAR, out=str(out), threads=1, seed=seed, vtk_frames=0), progress=None)
        ends[name] = np.load(out / "fields.npz")
    for key in ("pos", "stress", "maxDamage", "strengthFactor"):
        assert np.array_equal(ends["a"][key], ends["b"][key]), key
    assert not np.array_equal(ends["a"]["strengthFactor"], ends["c"]["strengthFactor"])
    assert not np.array_equal(ends["a"]["stress"], ends["c"]["stress"])
    f = ends["a"]["strengthFactor"]
    # 144 particles correlated over 4 mm (2 spacings): a loose test of the marginal law;
    # tests/python/test_materials.py checks it on large fields
    assert f.mean() == pytest.approx(1.0, abs=0.06) and f.std() == pytest.approx(0.1, abs=0.05)


def test_tiny_disc_linear_shrinkage(tmp_path):
    out = tmp_path / "disc"
    summ = runs.run("disc", dict(TINY_DISC, out=str(out), threads=1), progress=None)
    check_schema(summ)
    assert summ["measures"]["n_transverse_cracks"] is None  # not a bar
    f = np.load(out / "fields.npz")
    z = f["refPos"][:, 2]
    top, bottom = z > z.max() - 1e-9, z < z.min() + 1e-9
    # the discs' default loading is the paper's shrinkage stress E x strain: the
    # eigenstrain 3 (1 - 2 nu) x the strain, nu = 0.2 for the disc material
    assert "shrinkage stress" in summ["parameters"]["loading"]
    assert np.allclose(f["shrinkage"][top], -0.02 * 1.8)
    assert np.allclose(f["shrinkage"][bottom], -0.01 * 1.8)
    check_vtk(out, summ["particles"])
    check_png(out / "sph_crack_maps.png", (400, 1000))


def test_background_run_writes_outputs(tmp_path):
    out = tmp_path / "bg"
    r = runs.run(
        "bar", dict(TINY_BAR, duration=0.005, out=str(out), threads=1), progress=None, background=True
    )
    assert isinstance(r, runs.Run)
    O.wait()
    assert r.controller.done and r.controller.error is None
    summ = json.loads((out / "summary.json").read_text())
    check_schema(summ)
    assert summ["final_shrinkage"] == pytest.approx(-0.05)


@pytest.mark.parametrize(
    "kind, opts, name",
    [
        ("bar", {"spacing": 0.01}, "spacing"),  # larger than the 8 mm thickness
        ("bar", {"thickness": -0.008}, "thickness"),
        ("bar", {"length": 0.0}, "length"),
        ("bar", {"gwc": 150.0}, "gwc"),
        ("bar", {"gwc": 0.8}, "gwc"),
        ("bar", {"shrinkage": 0.05}, "shrinkage"),
        ("bar", {"damping": 1.0}, "damping"),
        ("bar", {"duration": 0.0}, "duration"),
        ("bar", {"density_scale": float("nan")}, "density_scale"),
        ("bar", {"threads": 0}, "threads"),
        ("disc", {"spacing": 0.005, "thickness": 0.004}, "spacing"),
        ("disc", {"diameter": -1.0}, "diameter"),
        ("disc", {"top_shrinkage": 0.02}, "top_shrinkage"),
    ],
)
def test_bad_input_raises_before_building(kind, opts, name, tmp_path):
    with pytest.raises(ValueError, match=name):
        runs.run(kind, dict(opts, out=str(tmp_path / "x")), progress=None)
    assert len(O.bodies) == 0
    assert not (tmp_path / "x").exists()


def test_command_line_units_and_defaults():
    opts = runs.parse_options("bar", ["--thickness", "12", "--spacing", "1.5", "--shrinkage", "-0.03"])
    assert opts["thickness"] == pytest.approx(0.012)
    assert opts["spacing"] == pytest.approx(0.0015)
    assert opts["length"] == pytest.approx(0.25)
    assert opts["shrinkage"] == -0.03
    setup = runs.prepare("bar", opts)
    assert setup.opts["out"] == str(Path("out") / "werribee-h12-dx1.5")
    assert runs.prepare("disc", runs.parse_options("disc", [])).opts["out"] == str(
        Path("out") / "disc-h8-dx2"
    )


def test_script_end_to_end(tmp_path):
    out = tmp_path / "script"
    cmd = yade_command() + [
        "-n",
        "-x",
        str(ROOT / "scripts" / "werribee.py"),
        "--length",
        "24",
        "--width",
        "8",
        "--thickness",
        "6",
        "--duration",
        "0.01",
        "--vtk-every",
        "50",
        "--out",
        str(out),
    ]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert "done:" in p.stdout
    assert "iter " in p.stdout  # the progress line, with the resident memory in GiB
    line = next(x for x in p.stdout.splitlines() if x.startswith("iter "))
    gib = float(line.split("memory")[1].split("GiB")[0])
    assert 0.1 < gib < 4.0
    summ = json.loads((out / "summary.json").read_text())
    check_schema(summ)
    assert summ["particles"] == 144
    assert (out / "sph_crack_maps.png").is_file()
    check_vtk(out, 144)


@pytest.mark.parametrize(
    "args, word",
    [
        (["--spacing", "10"], "spacing"),
        (["--thickness", "-8"], "thickness"),
        (["--gwc", "150"], "gwc"),
    ],
)
def test_script_bad_input_one_line(tmp_path, args, word):
    cmd = (
        yade_command()
        + ["-n", "-x", str(ROOT / "scripts" / "werribee.py")]
        + args
        + ["--out", str(tmp_path / "x")]
    )
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert p.returncode == 2
    assert "Traceback" not in p.stderr
    errors = [line for line in p.stderr.splitlines() if "error:" in line]
    assert len(errors) == 1 and word in errors[0], p.stderr
    assert not (tmp_path / "x").exists()
