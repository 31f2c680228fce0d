"""hmsph.framework.callbacks (the PyRunner registry), progress and memory: the command
string calls what is registered under its name, and nothing once it is removed."""
import time

import numpy as np
import pytest

from hmsph.framework import callbacks, memory, progress


def run_command(cmd):
    exec(cmd, {})  # what a PyRunner does with its command string


def test_command_calls_the_registered_callback():
    calls = []
    cmd = callbacks.register("testRunner", lambda: calls.append(1))
    assert cmd == callbacks.command("testRunner")
    run_command(cmd)
    run_command(cmd)
    assert calls == [1, 1]
    # a new scene of the same kind replaces the callback
    callbacks.register("testRunner", lambda: calls.append(2))
    run_command(cmd)
    assert calls == [1, 1, 2]
    callbacks.unregister("testRunner")
    run_command(cmd)  # nothing registered: nothing happens
    assert calls == [1, 1, 2]
    assert callbacks.active("testRunner") is None


def test_registered_block_removes_its_callback_even_on_error():
    calls = []
    with pytest.raises(RuntimeError):
        with callbacks.registered("testBlock", lambda: calls.append("a")) as cmd:
            run_command(cmd)
            raise RuntimeError("the run failed")
    run_command(cmd)
    assert calls == ["a"]
    # two names do not see each other
    with callbacks.registered("one", lambda: calls.append(1)) as c1, callbacks.registered(
        "two", lambda: calls.append(2)
    ) as c2:
        run_command(c2)
        run_command(c1)
    assert calls == ["a", 2, 1]


def test_register_refuses_what_cannot_be_called():
    with pytest.raises(ValueError, match="callback"):
        callbacks.register("x", 3)
    with pytest.raises(ValueError, match="name"):
        callbacks.register("", print)


def test_eta_and_clock():
    assert progress.eta_s(10.0, 0.25) == pytest.approx(30.0)
    assert progress.eta_s(10.0, 1.0) == 0.0
    assert progress.eta_s(10.0, 1.2) == 0.0  # past the end: nothing left
    assert progress.eta_s(10.0, 0.0) != progress.eta_s(10.0, 0.0)  # NaN before any progress
    clock = progress.Clock(0.05)
    assert not clock.due()
    time.sleep(0.06)
    assert clock.due() and not clock.due()  # once per period
    assert clock.wall_s() >= 0.06


def test_say_flushes(capsys):
    progress.say("iter 1")
    assert capsys.readouterr().out == "iter 1\n"


def test_peak_memory():
    kb = memory.peak_rss_kb()
    assert kb > 10_000  # a Python with numpy: > 10 MB
    assert memory.peak_memory_mb() == pytest.approx(kb / 1024, rel=0.01)


def test_resident_memory_is_the_kernels_figure_and_follows_an_allocation():
    def vm_rss_kb():
        for line in open("/proc/self/status"):
            if line.startswith("VmRSS:"):
                return int(line.split()[1])

    before = memory.resident_kb()
    assert before == pytest.approx(vm_rss_kb(), abs=2048)  # the same count, within 2 MB
    block = np.ones(200 * 2**20 // 8)  # 200 MiB, every page touched
    grown = memory.resident_kb() - before
    assert grown == pytest.approx(200 * 1024, rel=0.05)
    assert memory.resident_mb() == pytest.approx(memory.resident_kb() / 1024, abs=1.0)
    assert memory.peak_rss_kb() >= memory.resident_kb() - 1024
    del block
