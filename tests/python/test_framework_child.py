"""hmsph.framework.child: which yade the child runs use, their command lines, and a
child run's output, exit status, timeout and measures (with sh instead of YADE)."""
import os
import sys
from pathlib import Path

import pytest

from hmsph.framework import child, threads


@pytest.fixture
def no_yade_env(monkeypatch):
    monkeypatch.delenv(child.YADE_ENV, raising=False)
    monkeypatch.delenv("YADE_PREFIX", raising=False)


def fake_build_tree(tmp_path):
    prefix = tmp_path / "build" / "yade-prefix"
    prefix.mkdir(parents=True)
    wrapper = tmp_path / "build" / "yade-hmsph"
    wrapper.write_text('#!/bin/sh\nexec yade "$@"\n')
    wrapper.chmod(0o755)
    return prefix, wrapper


def test_explicit_yade_first(monkeypatch, tmp_path):
    prefix, _ = fake_build_tree(tmp_path)
    monkeypatch.setenv(child.YADE_ENV, "env-yade --flag")
    monkeypatch.setenv("YADE_PREFIX", str(prefix))
    assert child.yade_command("my yade 'with space'") == ["my", "yade", "with space"]
    # then the environment variable
    assert child.yade_command(None) == ["env-yade", "--flag"]
    assert child.yade_command("") == ["env-yade", "--flag"]


def test_build_tree_wrapper_next_to_the_prefix(no_yade_env, monkeypatch, tmp_path):
    prefix, wrapper = fake_build_tree(tmp_path)
    monkeypatch.setenv("YADE_PREFIX", str(prefix))
    assert child.build_tree_yade() == wrapper
    assert child.yade_command() == [str(wrapper)]


def test_source_tree_build_then_debian_yade(no_yade_env, monkeypatch, tmp_path):
    # this checkout's build/yade-hmsph when there is one (no YADE_PREFIX)
    here = Path(child.__file__).resolve().parents[3] / "build" / "yade-hmsph"
    found = child.build_tree_yade()
    assert found == (here if here.is_file() else None)
    # no build tree at all: Debian's yade
    monkeypatch.setattr(child, "build_tree_yade", lambda: None)
    monkeypatch.setattr(child.shutil, "which", lambda name: None)
    assert child.yade_command() == ["/usr/bin/yade"]
    monkeypatch.setattr(child.shutil, "which", lambda name: "/opt/bin/" + name)
    assert child.yade_command() == ["/opt/bin/yade"]


def test_script_command():
    assert child.script_command(["yade-hmsph"], Path("/s/werribee.py"), ["--out", Path("o")], threads=2) == [
        "yade-hmsph",
        "-j2",
        "-n",
        "-x",
        "/s/werribee.py",
        "--out",
        "o",
    ]
    assert child.script_command("python3 /usr/bin/yade", "disc.py") == [
        "python3",
        "/usr/bin/yade",
        "-n",
        "-x",
        "disc.py",
    ]


def test_child_env_drops_the_batch_and_restart_markers(monkeypatch):
    monkeypatch.setenv("YADE_BATCH", "t")
    monkeypatch.setenv(threads.RESTART_ENV, "1")
    env = child.child_env({"OMP_NUM_THREADS": "3"})
    assert "YADE_BATCH" not in env and threads.RESTART_ENV not in env
    assert env["PYTHONUNBUFFERED"] == "1" and env["OMP_NUM_THREADS"] == "3"
    assert os.environ["YADE_BATCH"] == "t"  # this process keeps its own


def test_run_passes_lines_and_measures(tmp_path):
    lines = []
    log = tmp_path / "run.log"
    r = child.run(["sh", "-c", "echo one; echo two >&2; exit 3"], on_line=lines.append, log=log)
    assert lines == ["one", "two"]  # stderr merged, in order
    assert log.read_text() == "one\ntwo\n"
    assert r.returncode == 3 and r.reason == "exit status 3" and not r.timed_out
    assert r.tail == ["one", "two"]
    assert r.wall_s >= 0 and r.cpu_s >= 0 and r.peak_memory_mb > 0
    assert len(r.load_average) == 2


def test_run_keeps_the_tail_and_stops_at_the_timeout():
    r = child.run([sys.executable, "-c", "print(*range(100), sep='\\n')"], tail_lines=3)
    assert r.returncode == 0 and r.tail == ["97", "98", "99"]
    r = child.run(["sh", "-c", "echo started; sleep 30"], timeout=0.5)
    assert r.timed_out and r.wall_s < 20
    assert r.reason == "killed by signal SIGTERM"
    assert child.exit_reason(-9) == "killed by signal SIGKILL"
