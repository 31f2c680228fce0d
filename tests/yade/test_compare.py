"""scripts/compare.py end to end: a short bar through both models (each in its own
YADE process), the table complete for both, the figure drawn; the same from the saved
outputs; one model failing while the other's results are still shown."""
import json
import math
import os
import stat
import subprocess
from pathlib import Path

import numpy as np
import pytest
from yade_command import yade_command

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "compare.py"

#: A short bar: 60 x 10 x 4 mm at 2 mm, 300 particles per model (+ their bases).
SMALL = [
    "--length",
    "60",
    "--width",
    "10",
    "--thickness",
    "4",
    "--spacing",
    "2",
    "--shrinkage",
    "-0.03",
    "--duration",
    "0.05",
    "--threads",
    "1",
    "--progress-period",
    "1",
]

ROW_KEYS = [
    "status",
    "particles",
    "fixed_particles",
    "interactions",
    "time_steps",
    "dt_s",
    "simulated_time_s",
    "wall_time_s",
    "process_wall_time_s",
    "process_cpu_time_s",
    "peak_memory_mb",
    "first_crack_shrinkage",
    "final_shrinkage",
    "cracked_particles",
    "n_transverse_cracks",
    "transverse_spacing_mean_mm",
    "transverse_spacing_ends_mm",
    "crack_intensity_factor",
    "total_crack_length_mm",
    "mean_crack_width_mm",
    "n_segments",
    "n_junctions",
    "n_clods",
    "crack_depth_mean_mm",
    "crack_depth_max_mm",
]


def _env():
    env = dict(os.environ)
    env.pop("YADE_BATCH", None)
    return env


def _run(args, cwd, timeout=240):
    cmd = yade_command() + ["-n", "-x", str(SCRIPT)] + args
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=cwd, env=_env())


@pytest.fixture(scope="module")
def both(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("compare")
    out = tmp / "cmp"
    p = _run(SMALL + ["--out", str(out)], tmp)
    return p, out


def _rows(doc):
    return {r["key"]: r for r in doc["rows"]}


def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _check_figure(path, min_dark=50):
    from matplotlib import image

    img = image.imread(str(path))
    assert img.ndim == 3 and img.shape[0] >= 300 and img.shape[1] >= 600
    grey = img[..., :3].mean(axis=2)
    assert grey.std() > 0.05  # not blank
    assert np.count_nonzero(grey < 0.1) >= min_dark  # black crack pixels


def _check_model_column(rows, model, *, live=True):
    assert rows["status"][model] == "ok"
    for key in ROW_KEYS:
        if key == "status" or (key.startswith("process_") and not live):
            continue
        v = rows[key][model]
        if key == "transverse_spacing_mean_mm" and rows["n_transverse_cracks"][model] < 2:
            assert v is None  # undefined for fewer than two cracks
            continue
        assert _is_number(v), (model, key, v)
    # It cracked.
    assert rows["cracked_particles"][model] > 0
    assert rows["first_crack_shrinkage"][model] < 0
    assert rows["crack_intensity_factor"][model] > 0
    assert rows["total_crack_length_mm"][model] > 0
    assert rows["particles"][model] == 30 * 5 * 2
    assert rows["final_shrinkage"][model] == pytest.approx(-0.03, rel=1e-3)
    assert 0 < rows["time_steps"][model] < 5000


def test_both_models_table_and_figure(both):
    p, out = both
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    # Each run's progress lines pass through, prefixed by the model.
    for m in ("SPH", "DEM"):
        assert any(line.startswith(f"[{m}] iter ") for line in p.stdout.splitlines()), m
        assert f"[{m}] done:" in p.stdout
    assert "transverse cracks" in p.stdout  # the printed table
    doc = json.loads((out / "comparison.json").read_text())
    assert doc["mode"] == "runs"
    rows = _rows(doc)
    assert list(rows) == ROW_KEYS
    for m in ("SPH", "DEM"):
        _check_model_column(rows, m)
        info = doc["models"][m]
        assert info["exit_status"] == 0
        assert info["measures_match_saved"] is True  # maps rebuilt from the outputs
        assert info["process_peak_memory_mb"] > 50
        assert Path(info["log"]).is_file()
        # The child's own summary, wall time and memory.
        s = json.loads((out / m.lower() / "summary.json").read_text())
        assert s["model"] == m
        assert rows["wall_time_s"][m] == pytest.approx(s["wall_time_s"])
        assert rows["peak_memory_mb"][m] == pytest.approx(s["peak_memory_mb"])
        assert rows["process_wall_time_s"][m] >= rows["wall_time_s"][m]
    # Same options for both.
    sph = json.loads((out / "sph" / "summary.json").read_text())
    dem = json.loads((out / "dem" / "summary.json").read_text())
    assert sph["sample"]["dims_m"] == pytest.approx(dem["sample"]["dims_m"])
    for key in ("damping", "density_scale", "shrinkage", "gwc"):
        assert sph["parameters"][key] == dem["dem"]["parameters"][key], key
    assert sph["parameters"]["duration"] == dem["dem"]["parameters"]["duration_s"] == 0.05
    md = (out / "comparison.md").read_text()
    for r in doc["rows"]:
        assert f"| {r['label']}" in md
    assert "| status | ok | ok |" in md
    _check_figure(out / "comparison.png")


def test_from_outputs_reads_the_same(both, tmp_path):
    p, out = both
    assert p.returncode == 0
    again = tmp_path / "again"
    # Given DEM first: the folders are told apart by their summaries.
    q = _run(
        ["--from-outputs", str(out / "dem"), str(out / "sph"), "--out", str(again)], tmp_path, timeout=120
    )
    assert q.returncode == 0, q.stdout[-3000:] + q.stderr[-3000:]
    doc = json.loads((again / "comparison.json").read_text())
    assert doc["mode"] == "from_outputs"
    rows, live = _rows(doc), _rows(json.loads((out / "comparison.json").read_text()))
    assert "process_wall_time_s" not in rows and "process_cpu_time_s" not in rows
    for m in ("SPH", "DEM"):
        _check_model_column(rows, m, live=False)
        for key in rows:
            assert rows[key][m] == live[key][m], (m, key)
    assert set(live) - set(rows) == {"process_wall_time_s", "process_cpu_time_s"}
    _check_figure(again / "comparison.png")


def test_a_failed_model_is_reported_and_the_other_shown(tmp_path):
    # A yade command whose DEM run fails at run time (exit status 3); SPH runs.
    fake = tmp_path / "fake-yade"
    real = " ".join(f"'{c}'" for c in yade_command())
    fake.write_text(
        "#!/bin/sh\n"
        'case "$*" in *dem_werribee.py*) '
        "echo 'dem_werribee.py: error: simulated failure' >&2; exit 3;; esac\n"
        f'exec {real} "$@"\n'
    )
    fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
    out = tmp_path / "cmp"
    p = _run(SMALL + ["--duration", "0.02", "--yade", str(fake), "--out", str(out)], tmp_path)
    assert p.returncode == 1, p.stdout[-3000:] + p.stderr[-3000:]
    assert "the DEM run FAILED: exit status 3" in p.stderr
    assert "simulated failure" in p.stderr
    doc = json.loads((out / "comparison.json").read_text())
    rows = _rows(doc)
    assert rows["status"]["DEM"].startswith("FAILED (exit status 3")
    assert rows["status"]["SPH"] == "ok"
    assert rows["n_transverse_cracks"]["DEM"] is None
    assert _is_number(rows["crack_intensity_factor"]["SPH"]) and rows["cracked_particles"]["SPH"] > 0
    md = (out / "comparison.md").read_text()
    assert "DEM run failed: exit status 3" in md and "simulated failure" in md
    _check_figure(out / "comparison.png", min_dark=10)  # the SPH maps alone


def test_bad_option_stops_before_running(tmp_path):
    out = tmp_path / "x"
    p = _run(["--spacing", "10", "--thickness", "8", "--out", str(out)], tmp_path, timeout=120)
    assert p.returncode == 2
    errors = [line for line in p.stderr.splitlines() if "error:" in line]
    assert len(errors) == 1 and "spacing" in errors[0], p.stderr
    assert "Traceback" not in p.stderr
    assert not (out / "sph").exists() and not (out / "dem").exists()


def test_timeout_stops_the_runs(tmp_path):
    out = tmp_path / "cmp"
    p = _run(SMALL + ["--timeout", "1", "--out", str(out)], tmp_path, timeout=120)
    assert p.returncode == 1
    doc = json.loads((out / "comparison.json").read_text())
    for m in ("SPH", "DEM"):
        assert doc["models"][m]["status"] == "failed"
        assert doc["models"][m]["reason"].startswith("timed out after 1 s"), doc["models"][m]["reason"]
        assert f"the {m} run FAILED: timed out" in p.stderr
    assert doc["figure"] is None
