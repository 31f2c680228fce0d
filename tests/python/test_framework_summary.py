"""hmsph.framework.summary: the shared keys, their check, and the JSON round trip."""
import json

import numpy as np
import pytest

from hmsph.framework import summary


def shared(**over):
    kw = dict(
        model="SPH",
        sample={"kind": "bar"},
        particles=np.int64(300),
        fixed_particles=150,
        interactions=4000,
        time_steps=np.int32(120),
        dt_s=np.float64(2.5e-4),
        simulated_time_s=0.03,
        wall_time_s=1.5,
        first_crack_shrinkage=np.float64(-0.004),
        final_shrinkage=-0.05,
    )
    kw.update(over)
    return summary.shared(**kw)


def test_shared_keys_in_order_and_plain():
    s = shared()
    keys = list(summary.SCHEMA)
    # everything up to final_shrinkage; the model adds its count and measures after
    assert (
        list(s)
        == keys[: keys.index("final_shrinkage") + 1]
        == [
            "model",
            "sample",
            "particles",
            "fixed_particles",
            "interactions",
            "time_steps",
            "dt_s",
            "simulated_time_s",
            "wall_time_s",
            "peak_memory_mb",
            "first_crack_shrinkage",
            "final_shrinkage",
        ]
    )
    assert type(s["particles"]) is int and type(s["time_steps"]) is int
    assert type(s["dt_s"]) is float and s["first_crack_shrinkage"] == -0.004
    assert s["peak_memory_mb"] > 10
    assert shared(first_crack_shrinkage=None)["first_crack_shrinkage"] is None
    with pytest.raises(ValueError, match="model"):
        shared(model="FEM")


def test_check_names_what_is_wrong():
    s = dict(shared(), full_fractures=3, measures={"n_clods": 2})
    assert summary.check(s) is s and summary.problems(s) == []
    bad = dict(s, time_steps=12.0, particles=True)
    del bad["measures"]
    found = summary.problems(bad)
    assert any(p.startswith("time_steps: float") for p in found)
    assert any(p.startswith("particles: bool") for p in found)
    assert "measures: missing" in found
    with pytest.raises(ValueError, match="measures: missing"):
        summary.check(bad)


def test_save_and_load(tmp_path):
    s = dict(
        shared(),
        measures={
            "cif": np.float32(0.25),
            "positions": np.array([0.01, 0.02]),
            "spacing": float("nan"),
            "bar": np.bool_(True),
        },
    )
    path = summary.save(s, tmp_path / "deep" / "summary.json")
    assert path == tmp_path / "deep" / "summary.json"
    text = path.read_text()
    assert text.endswith("}\n") and "NaN" not in text
    back = summary.load(path)
    assert back == json.loads(text)
    assert back["measures"] == {"cif": 0.25, "positions": [0.01, 0.02], "spacing": None, "bar": True}
    assert back["particles"] == 300 and back["first_crack_shrinkage"] == -0.004
    assert summary.problems(back) == []


def test_commit_names_the_checkout_and_its_changes(tmp_path):
    import subprocess

    def git(*args):
        subprocess.run(["git", "-C", str(tmp_path), *args], check=True, capture_output=True)

    assert summary.commit(tmp_path) == "unknown (not a git checkout)"
    git("init", "-q")
    (tmp_path / "a.txt").write_text("one\n")
    git("add", "a.txt")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "first")
    head = subprocess.run(
        ["git", "-C", str(tmp_path), "rev-parse", "--short", "HEAD"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    assert summary.commit(tmp_path) == head and len(head) >= 7
    (tmp_path / "new.txt").write_text("untracked\n")
    assert summary.commit(tmp_path) == head  # untracked files are no change
    (tmp_path / "a.txt").write_text("two\n")
    assert summary.commit(tmp_path) == head + "+changes"


def test_statements_print_each_verdict_and_return_the_records_and_whether_all_passed():
    import io

    out = io.StringIO()
    records, passed = summary.statements([("a holds", True, "1 < 2"), ("b holds", 0, "3 > 2")], out=out)
    assert out.getvalue().splitlines() == ["passed: a holds: 1 < 2", "FAILED: b holds: 3 > 2"]
    assert records == [
        {"statement": "a holds", "passed": True, "measured": "1 < 2"},
        {"statement": "b holds", "passed": False, "measured": "3 > 2"},
    ]
    assert passed is False
    assert summary.statements([("a holds", True, "-")], out=io.StringIO())[1] is True
