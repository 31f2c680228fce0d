"""hmsph.framework.threads without YADE: which thread count a run asks for, and when
YADE is (not) restarted for it. A fake yade.runtime stands for YADE's command line."""
import sys
import types

import pytest

from hmsph.framework import threads


@pytest.fixture
def fake_yade(monkeypatch):
    """A yade.runtime whose opts look like `yade [-jN] -n -x run.py --out o`."""

    def make(threads_opt=None, cores=None, script="run.py"):
        yade = types.ModuleType("yade")
        rt = types.ModuleType("yade.runtime")
        rt.opts = types.SimpleNamespace(threads=threads_opt, cores=cores, script=script)
        yade.runtime = rt
        monkeypatch.setitem(sys.modules, "yade", yade)
        monkeypatch.setitem(sys.modules, "yade.runtime", rt)
        for var in ("YADE_BATCH", threads.RESTART_ENV):  # absent, and restored afterwards
            monkeypatch.setenv(var, "")
            monkeypatch.delenv(var)
        return rt

    return make


def test_requested_threads(fake_yade, monkeypatch):
    assert threads.requested(3, default=2) == 3  # --threads wins
    fake_yade()
    assert threads.requested(None, default=2) == 2  # plain `yade script.py`: the run's default
    assert threads.requested(None) is None  # no default: what YADE has
    fake_yade(threads_opt=4)
    assert threads.requested(None, default=2) is None  # yade -j4 given: use it
    fake_yade(cores="0,1")
    assert threads.requested(None, default=2) is None
    fake_yade()
    monkeypatch.setenv("YADE_BATCH", "table.txt")
    assert threads.requested(None, default=2) is None  # yade-batch sets the threads


def test_requested_outside_yade(monkeypatch):
    monkeypatch.setitem(sys.modules, "yade", None)  # import yade fails
    monkeypatch.setitem(sys.modules, "yade.runtime", None)
    assert threads.requested(None, default=2) is None
    assert threads.requested(2) == 2


def test_restart_execs_yade_once_with_j(fake_yade, monkeypatch):
    fake_yade()
    calls = []
    monkeypatch.setattr(threads.os, "execv", lambda exe, argv: calls.append((exe, argv)))
    monkeypatch.setattr(
        sys, "yade_argv", ["/usr/bin/yade", "-n", "-x", "run.py", "--out", "o"], raising=False
    )
    threads.restart(2)
    assert calls == [
        (sys.executable, [sys.executable, "/usr/bin/yade", "-n", "-x", "-j2", "run.py", "--out", "o"])
    ]
    # the restarted process has the marker: no second restart
    assert threads.os.environ[threads.RESTART_ENV] == "1"
    assert threads.restart(4) is False and len(calls) == 1


def test_no_restart_without_a_yade_command_line(fake_yade, monkeypatch):
    fake_yade(script="other.py")
    monkeypatch.setattr(threads.os, "execv", lambda *a: pytest.fail("must not restart"))
    monkeypatch.delattr(sys, "yade_argv", raising=False)
    assert threads.restart(2) is False  # not run by the yade launcher
    monkeypatch.setattr(sys, "yade_argv", ["/usr/bin/yade", "-x", "run.py"], raising=False)
    assert threads.restart(2) is False  # the script is not in its arguments
    fake_yade()
    monkeypatch.setenv("YADE_BATCH", "t")
    assert threads.restart(2) is False
    assert threads.ensure(None) is True
