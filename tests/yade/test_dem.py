"""The DEM bar (py/hmsph/dem/, scripts/dem_werribee.py): calibration, direct tension,
a small drying bar, the summary schema, the script's command line and bad input.

Runs under tests/yade/conftest.py (YADE booted, O.reset() around each test). About a
minute in all on 2 cores."""
import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from yade import O

from hmsph import analysis, dem, materials
from hmsph.framework import summary

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "dem_werribee.py"
CLAY = materials.werribee_clay(80)

#: The keys the SPH script's summary.json shares (scripts/compare.py reads them).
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
    "broken_bonds": int,
    "measures": dict,
}


# ------------------------------------------------------------------ calibration


def test_calibration_from_the_clay():
    dx = 0.002
    c = dem.calibrate(CLAY, dx)
    E, nu, sig = CLAY.young, CLAY.poisson, CLAY.tensile_strength
    assert c.lattice_modulus == pytest.approx(E / (1 - nu))
    assert c.kn == pytest.approx(E / (1 - nu) * dx)
    assert c.ks / (2 * dx) == pytest.approx(E / (2 * (1 + nu)))  # G_lat = G
    assert c.bond_tensile_force == pytest.approx(sig * dx * dx)
    assert c.bond_shear_force == pytest.approx(CLAY.cohesion * dx * dx)
    # what JCFpm is given: kn = young R, FnMax = tensileStrength pi R^2, m = rho 4/3 pi R^3
    R = dx / 2
    assert c.jcfpm_young * R == pytest.approx(c.kn)
    assert c.jcfpm_tensile_strength * math.pi * R * R == pytest.approx(c.bond_tensile_force)
    assert c.jcfpm_density * 4 / 3 * math.pi * R**3 == pytest.approx(CLAY.density * dx**3)
    assert c.first_crack_shrinkage == pytest.approx(-3 * CLAY.first_crack_strain)
    # the brittle bond releases sig^2 dx / (2 E_lat), far below G_I at this size
    assert c.bond_fracture_energy == pytest.approx(sig**2 * dx / (2 * c.lattice_modulus))
    assert c.bond_fracture_energy < 0.1 * CLAY.G_I
    assert c.timestep < c.critical_timestep
    young = dem.calibrate(CLAY, dx, modulus="young", mass_scaling=4)
    assert young.lattice_modulus == pytest.approx(E)
    assert young.particle_mass == pytest.approx(4 * CLAY.density * dx**3)
    assert young.timestep == pytest.approx(2 * dem.calibrate(CLAY, dx, modulus="young").timestep)


def test_direct_tension_breaks_at_the_tensile_strength():
    """A bonded block pulled along x: peak stress sigma_t to 1 % without scatter; the
    modulus to 2 %. With the default 2 % strength scatter the weakest bonds start the
    failure: within 10 % below sigma_t."""
    c = dem.calibrate(CLAY, 0.002)
    r = dem.tension_test(c, cells=(12, 3, 3), scatter=0.0)
    assert r["peak_stress_pa"] == pytest.approx(CLAY.tensile_strength, rel=0.01)
    assert r["peak_strain"] == pytest.approx(c.break_strain, rel=0.02)
    assert r["modulus_pa"] == pytest.approx(c.lattice_modulus, rel=0.02)
    assert r["broken_bonds"] >= 9  # a whole cross-section let go
    O.reset()
    r = dem.tension_test(c, cells=(12, 3, 3), scatter=dem.DEFAULTS["scatter"])
    assert 0.9 * CLAY.tensile_strength < r["peak_stress_pa"] <= 1.0 * CLAY.tensile_strength


# ------------------------------------------------------------------ drying bar


def test_bar_layout_and_bonds():
    lay = dem.bar_layout(0.008, 0.002, length=0.02, width=0.01)
    assert lay.grid == (10, 5, 4) and lay.n_real == 200 and lay.n_fixed == 50
    assert np.allclose(lay.base_positions[:, 2], -0.001)
    scene = dem.build_bar(lay, dem.calibrate(CLAY, 0.002))
    # six axis neighbours: 9*5*4 + 10*4*4 + 10*5*3 real bonds, one base bond per column
    assert scene.n_bonds == 180 + 160 + 150
    assert scene.n_base_bonds == 50
    assert O.interactions.countReal() == scene.n_bonds + scene.n_base_bonds
    fn = [i.phys.FnMax for i in O.interactions if i.isReal]
    assert max(fn) == dem.RIGID_BOND_FORCE


def test_small_bar_cracks_and_summary(tmp_path):
    """A 100 x 20 x 8 mm bar at 2 mm (2000 spheres) dried to -3 %: bonds break, the
    top map shows a transverse crack, the summary has the shared schema."""
    out = tmp_path / "dem"
    opts = dem.parse_options(
        [
            "--length",
            "100",
            "--width",
            "20",
            "--thickness",
            "8",
            "--spacing",
            "2",
            "--shrinkage",
            "-0.03",
            "--duration",
            "0.2",
            "--out",
            str(out),
            "--no-vtk",
        ]
    )
    s = dem.run(opts, progress=None)
    assert s["broken_bonds"] > 0
    m = s["measures"]
    assert m["n_transverse_cracks"] >= 1
    assert m["crack_intensity_factor"] > 0
    assert s["first_crack_shrinkage"] is not None
    # the first bond breaks near the restrained-layer estimate 3 sig_t (1-nu)/E
    est = dem.calibrate(CLAY, 0.002).first_crack_shrinkage
    assert 1.05 * est <= s["first_crack_shrinkage"] <= 0.85 * est
    assert s["particles"] == 50 * 10 * 4 and s["fixed_particles"] == 500
    saved = analysis.load_summary(out / "summary.json")
    for key, typ in SCHEMA.items():
        assert key in saved, key
        assert isinstance(saved[key], typ), (key, saved[key])
    assert saved["model"] == "DEM"
    assert summary.problems(saved) == []
    assert saved["sample"]["dims_m"] == {"length": 0.1, "width": 0.02, "thickness": 0.008}
    assert saved["sample"]["spacing_m"] == 0.002
    assert saved["final_shrinkage"] == pytest.approx(-0.03)
    assert saved["simulated_time_s"] == pytest.approx(0.2, rel=1e-3)
    assert saved["time_steps"] == math.ceil(0.2 / saved["dt_s"] - 1e-9)
    assert (out / "dem_crack_maps.png").stat().st_size > 1000


def test_radii_follow_the_eigenstrain():
    lay = dem.bar_layout(0.004, 0.002, length=0.01, width=0.004)
    c = dem.calibrate(CLAY, 0.002)
    scene = dem.build_bar(lay, c)
    r = dem.shrink(scene, -0.03, 0.01, progress=None)
    radii = [O.bodies[int(i)].shape.radius for i in scene.ids]
    assert np.allclose(radii, c.radius * (1 - 0.01), rtol=1e-9)
    assert all(O.bodies[int(i)].shape.radius == c.radius for i in scene.base_ids)
    assert r["final_shrinkage"] == pytest.approx(-0.03)


# ------------------------------------------------------------------ bad input


@pytest.mark.parametrize(
    "argv, name",
    [
        (["--spacing", "10", "--thickness", "8"], "--spacing"),
        (["--thickness", "0"], "--thickness"),
        (["--length", "-250"], "--length"),
        (["--width", "nan"], "--width"),
        (["--spacing", "0"], "--spacing"),
        (["--shrinkage", "0.02"], "shrinkage"),
        (["--duration", "0"], "--duration"),
        (["--damping", "1"], "--damping"),
        (["--gwc", "150"], "--gwc"),
    ],
)
def test_bad_options_name_the_parameter(argv, name):
    with pytest.raises(ValueError, match=name):
        dem.parse_options(argv)


def test_bad_arguments_name_the_parameter():
    with pytest.raises(ValueError, match="spacing"):
        dem.bar_layout(0.008, 0.01)
    with pytest.raises(ValueError, match="thickness"):
        dem.bar_layout(-0.008, 0.002)
    with pytest.raises(ValueError, match="length"):
        dem.bar_layout(0.008, 0.002, length=0)
    with pytest.raises(ValueError, match="spacing"):
        dem.calibrate(CLAY, 0)
    with pytest.raises(ValueError, match="modulus"):
        dem.calibrate(CLAY, 0.002, modulus="shear")
    with pytest.raises(ValueError, match="max_particles"):
        dem.bar_layout(8, 0.002, length=250, width=30)  # mm passed as metres
    assert len(O.bodies) == 0  # nothing was built


# ------------------------------------------------------------------ the script


def test_script_runs_under_yade(tmp_path):
    """`yade -n -x scripts/dem_werribee.py ...` passes its arguments through sys.argv
    and writes the outputs; a bad option exits with the parameter named."""
    env = dict(os.environ)
    env.pop("YADE_BATCH", None)
    out = tmp_path / "script"
    cmd = [
        "yade",
        "-j1",
        "-n",
        "-x",
        str(SCRIPT),
        "--length",
        "20",
        "--width",
        "6",
        "--thickness",
        "4",
        "--spacing",
        "2",
        "--duration",
        "0.02",
        "--out",
        str(out),
    ]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "iter" in p.stdout and "done:" in p.stdout
    s = json.loads((out / "summary.json").read_text())
    assert s["model"] == "DEM" and s["particles"] == 10 * 3 * 2
    assert (out / "dem_crack_maps.png").exists()
    assert list(out.glob("dem-spheres-*.vtk"))
    bad = subprocess.run(
        cmd[:5] + ["--spacing", "10", "--thickness", "8", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )
    assert bad.returncode != 0
    assert "--spacing" in bad.stderr
