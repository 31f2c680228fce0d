"""hmsph.compare without YADE: options, the child command lines, the VTK reader, the
table with a failed model (the end-to-end test is tests/yade/test_compare.py)."""

from pathlib import Path

import numpy as np
import pytest

from hmsph import compare, dem, runs


def test_defaults_and_units():
    o = compare.parse_options([])
    assert o["spacing"] == pytest.approx(0.002) and o["length"] == pytest.approx(0.25)
    assert o["shrinkage"] == -0.05 and o["density_scale"] == 4 and o["damping"] == 0.6
    assert o["out"] == str(Path("out") / "compare-h8-dx2")
    assert o["from_outputs"] is None
    o = compare.parse_options(
        [
            "--thickness",
            "12",
            "--spacing",
            "1.5",
            "--sph-args",
            "--crack-threshold 0.3",
            "--dem-args=--scatter 0.05",
            "--dem-args",
            "--seed 4",
        ]
    )
    assert o["out"] == str(Path("out") / "compare-h12-dx1.5")
    assert o["sph_args"] == ["--crack-threshold", "0.3"]
    assert o["dem_args"] == ["--scatter", "0.05", "--seed", "4"]


def test_defaults_come_from_the_models():
    # the options both models take, in the DEM's order, with the SPH bar's defaults
    assert compare.SHARED == (
        "length",
        "width",
        "thickness",
        "spacing",
        "shrinkage",
        "duration",
        "hold",
        "gwc",
        "damping",
        "density_scale",
        "threads",
        "progress_period",
    )
    assert all(k in dem.DEFAULTS and k in runs.DEFAULTS["bar"] for k in compare.SHARED)
    for k in compare.SHARED:
        if k not in ("threads", "progress_period"):
            assert compare.DEFAULTS[k] == runs.DEFAULTS["bar"][k], k
    assert (compare.DEFAULTS["threads"], compare.DEFAULTS["progress_period"]) == (2, 10.0)
    assert dem.DEFAULTS["shrinkage"] != compare.DEFAULTS["shrinkage"] == -0.05  # the SPH bar's, not the DEM's


def test_maps_from_outputs_use_the_models_rules(tmp_path):
    # A bar of 10 x 3 x 2 cells: column 5 fully fractured, column 2 damaged below the
    # SPH threshold, column 7 damaged above it. The DEM: column 3 lost bonds.
    from hmsph import samples

    bar = samples.werribee_bar(0.02, 0.006, 0.004, 0.002)
    ref = bar.real_positions
    i = np.round((ref[:, 0] - 0.001) / 0.002).astype(int)
    sample = dict(bar.summary(), footprint_m=list(bar.footprint))
    np.savez(
        tmp_path / "fields.npz",
        refPos=ref,
        maxDamage=np.select([i == 2, i == 7], [0.1, 0.5], 0.0),
        fullFractures=(i == 5).astype(int),
        opening=np.zeros(len(ref)),
    )
    maps = compare.sph_maps(tmp_path, {"sample": sample, "parameters": {"crack_threshold": 0.2}})
    assert np.nonzero(maps.top.any(axis=1))[0].tolist() == [5, 7]
    assert maps.top_value[7, 0] == 0.5
    vtk = tmp_path / "dem-spheres-00000100.vtk"
    broken = (i == 3).astype(int) * 2
    disp = np.zeros_like(ref)
    disp[:, 2] = 1e-4
    lines = ["# vtk DataFile Version 3.0.", "c", "ASCII", "DATASET POLYDATA", f"POINTS {len(ref)} double"]
    lines += [" ".join(map(str, p)) for p in ref + disp]
    lines += [f"POINT_DATA {len(ref)}", "SCALARS brokenBonds double 1", "LOOKUP_TABLE default"]
    lines += [str(b) for b in broken]
    lines += ["SCALARS damage double 1", "LOOKUP_TABLE default"] + [str(1.5 * b) for b in broken]  # > 1
    lines += ["VECTORS displacement double"] + [" ".join(map(str, d)) for d in disp]
    vtk.write_text("\n".join(lines) + "\n")
    maps = compare.dem_maps(tmp_path, {"sample": sample})
    assert np.nonzero(maps.top.any(axis=1))[0].tolist() == [3]
    assert np.nanmax(maps.top_value) == 1.0  # damage index clipped to 1
    assert maps.n_particles == len(ref)


def test_both_runs_get_the_same_options(tmp_path):
    o = compare.parse_options(
        ["--length", "60", "--duration", "0.05", "--out", str(tmp_path / "c"), "--sph-args", "--vtk-every 0"]
    )
    sph, dem = (compare.child_arguments(m, o) for m in ("SPH", "DEM"))

    def as_dict(args):
        return dict(zip(args[0::2], args[1::2]))

    a, b = as_dict(sph), as_dict(dem)
    shared = {k for k in a if k not in ("--out", "--vtk-every")}
    assert shared == {"--" + k.replace("_", "-") for k in compare.SHARED}
    for k in shared:
        assert a[k] == b[k], k
    assert a["--length"] == "60" and a["--spacing"] == "2" and a["--duration"] == "0.05"
    assert a["--vtk-every"] == "0" and "--vtk-every" not in b
    assert a["--out"] == str((tmp_path / "c" / "sph").resolve())
    assert b["--out"] == str((tmp_path / "c" / "dem").resolve())
    compare.check_child_arguments(o)  # both scripts accept them


@pytest.mark.parametrize(
    "argv, word",
    [
        (["--threads", "0"], "threads"),
        (["--spacing", "-1"], "spacing"),
        (["--timeout", "0"], "timeout"),
        (["--sph-args", "--out x"], "--out"),
    ],
)
def test_bad_options(argv, word):
    with pytest.raises(ValueError, match=word):
        compare.parse_options(argv)


def test_bad_model_options_are_caught_before_running():
    with pytest.raises(ValueError, match="spacing"):
        compare.check_child_arguments(compare.parse_options(["--spacing", "10"]))
    with pytest.raises(ValueError, match="DEM"):
        compare.check_child_arguments(compare.parse_options(["--dem-args", "--scatter 2"]))


def test_read_vtk_spheres(tmp_path):
    # The layout of YADE's export.VTKExporter.exportSpheres.
    path = tmp_path / "dem-spheres-00000000.vtk"
    path.write_text(
        "# vtk DataFile Version 3.0.\ncomment\nASCII\n\nDATASET POLYDATA\nPOINTS 2 double\n"
        "0.001 0.002 0.003\n0.004 0.005 0.006\n\nPOINT_DATA 2\nSCALARS radius double 1\n"
        "LOOKUP_TABLE default\n0.001\n0.001\n\nSCALARS damage double 1\nLOOKUP_TABLE default\n"
        "0\n0.5\n\nVECTORS displacement double\n1e-05 0 0\n-2e-05 0 1e-06\n"
    )
    v = compare.read_vtk_spheres(path)
    assert v["points"].shape == (2, 3) and v["points"][1, 2] == pytest.approx(0.006)
    assert np.allclose(v["damage"], [0, 0.5])
    assert np.allclose(v["displacement"][1], [-2e-5, 0, 1e-6])


def test_table_with_a_failed_model(tmp_path):
    ok = compare.ModelResult(model="SPH", out=tmp_path / "sph")
    ok.summary = {
        "model": "SPH",
        "particles": 300,
        "time_steps": 10,
        "first_crack_shrinkage": -0.004,
        "sph": {"cracked_particles_rule": 12},
    }
    ok.measures = {"n_transverse_cracks": 1, "crack_intensity_factor": 0.1, "transverse_spacing_mean_m": None}
    bad = compare.ModelResult(
        model="DEM",
        out=tmp_path / "dem",
        status="failed",
        reason="exit status 1",
        error_lines=["dem_werribee.py: error: boom"],
    )
    res = {"SPH": ok, "DEM": bad}
    rows = {r["key"]: r for r in compare.table_rows(res, live=False)}
    assert rows["status"]["SPH"] == "ok" and rows["status"]["DEM"] == "FAILED (exit status 1)"
    assert rows["particles"]["SPH"] == 300 and rows["particles"]["DEM"] is None
    assert rows["cracked_particles"]["SPH"] == 12
    assert "process_wall_time_s" not in rows
    md = compare.markdown(compare.table_rows(res, live=False), res, compare.parse_options([]), live=False)
    assert "| status | ok | FAILED (exit status 1) |" in md
    assert "**DEM run failed: exit status 1.**" in md and "boom" in md
    assert "| transverse cracks | 1 | – |" in md
