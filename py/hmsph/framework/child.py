"""Child YADE runs: which yade to start, the command line of a script run, and running
it while its output is passed on.

Which yade (:func:`yade_command`), in this order:

1. an explicit command (a script's ``--yade`` option), split like a shell;
2. the environment variable :data:`YADE_ENV` (``HMSPH_YADE``), split like a shell;
3. the build tree's ``yade-hmsph`` (Debian's yade with this build's plugin and Python
   package): the one next to ``$YADE_PREFIX`` when that is a build tree's prefix,
   else ``build/yade-hmsph`` of the source tree this package is loaded from;
4. Debian's ``yade`` (``yade`` on PATH, else ``/usr/bin/yade``).
"""

from __future__ import annotations

import os
import shlex
import shutil
import signal
import subprocess
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

from hmsph.framework import memory, threads

__all__ = [
    "YADE_ENV",
    "build_tree_yade",
    "yade_command",
    "script_command",
    "child_env",
    "exit_reason",
    "ChildRun",
    "run",
]

#: The environment variable that names the yade command of child runs.
YADE_ENV = "HMSPH_YADE"

#: The launcher a build tree writes next to its YADE prefix (cmake/yade-hmsph.in).
_WRAPPER = "yade-hmsph"


def build_tree_yade() -> Path | None:
    """The build tree's ``yade-hmsph``: next to ``$YADE_PREFIX`` (the build tree's
    prefix, as ctest and yade-hmsph set it), else in ``build/`` of the source tree this
    package is loaded from; None if there is none."""
    candidates = []
    if os.environ.get("YADE_PREFIX"):
        candidates.append(Path(os.environ["YADE_PREFIX"]).parent / _WRAPPER)
    candidates.append(Path(__file__).resolve().parents[3] / "build" / _WRAPPER)
    for c in candidates:
        if c.is_file() and os.access(c, os.X_OK):
            return c
    return None


def yade_command(explicit: str | None = None) -> list:
    """The yade command of child runs, as a list (see the module's docstring for the
    order): ``explicit``, else $HMSPH_YADE, else the build tree's yade-hmsph, else
    Debian's yade."""
    for cmd in (explicit, os.environ.get(YADE_ENV)):
        if cmd:
            return shlex.split(cmd)
    wrapper = build_tree_yade()
    if wrapper is not None:
        return [str(wrapper)]
    return [shutil.which("yade") or "/usr/bin/yade"]


def script_command(yade, script, args=(), *, threads: int | None = None) -> list:
    """``<yade> [-jN] -n -x <script> <args>``: a script run by a YADE without its
    window and prompt, which exits at the end. ``yade`` is a list (from
    :func:`yade_command`) or a string split like a shell."""
    cmd = shlex.split(yade) if isinstance(yade, str) else list(yade)
    if threads is not None:
        cmd.append(f"-j{int(threads)}")
    return cmd + ["-n", "-x", str(script)] + [str(a) for a in args]


def child_env(extra: dict | None = None) -> dict:
    """The environment of a child run: this one without the yade-batch marker and the
    thread-restart marker (the child is a run of its own), Python unbuffered (its
    lines arrive as they are printed), plus ``extra``."""
    env = dict(os.environ)
    for k in ("YADE_BATCH", threads.RESTART_ENV):
        env.pop(k, None)
    env["PYTHONUNBUFFERED"] = "1"
    env.update(extra or {})
    return env


def exit_reason(returncode: int) -> str:
    """'exit status N', or 'killed by signal NAME' for a negative return code."""
    if returncode < 0:
        try:
            name = signal.Signals(-returncode).name
        except ValueError:
            name = str(-returncode)
        return f"killed by signal {name}"
    return f"exit status {returncode}"


@dataclass
class ChildRun:
    """A finished child process.

    Attributes:
        command: what ran; returncode: its exit code (negative: killed by a signal).
        started: ``time.time()`` at the start; wall_s, cpu_s: wall and CPU (user +
            system) seconds [s]; peak_memory_mb: the child's peak resident memory [MB].
        load_average: the machine's 1-minute load average at the start and the end.
        timed_out: stopped after the timeout.
        tail: its last lines of output.
    """

    command: list
    returncode: int
    started: float
    wall_s: float
    cpu_s: float
    peak_memory_mb: float
    load_average: list
    timed_out: bool = False
    tail: list = field(default_factory=list)

    @property
    def reason(self) -> str:
        """How it ended: :func:`exit_reason` of its return code."""
        return exit_reason(self.returncode)


def _stopper(p, finished):
    """Stops the child's process group: SIGTERM, then SIGKILL after 10 s."""

    def stop():
        for sig, wait in ((signal.SIGTERM, 10.0), (signal.SIGKILL, 0.0)):
            try:
                os.killpg(p.pid, sig)
            except ProcessLookupError:
                return
            if finished.wait(wait):
                return

    return stop


def run(
    command,
    *,
    on_line=None,
    log=None,
    timeout: float | None = None,
    env: dict | None = None,
    tail_lines: int = 40,
    cwd=None,
) -> ChildRun:
    """Run ``command`` and wait for it.

    Its stdout and stderr are merged and read line by line: each line (without its
    newline) goes to ``on_line`` and to the file ``log`` (if given), the last
    ``tail_lines`` are kept. The child runs in its own process group, stopped as a
    whole after ``timeout`` wall seconds (or when this process is interrupted).
    ``env`` defaults to :func:`child_env`. Wall time, CPU time and peak memory are
    those of the child (from ``os.wait4``)."""
    cmd = [str(c) for c in command]
    tail = deque(maxlen=int(tail_lines))
    load0 = os.getloadavg()[0]
    t0 = time.time()
    timed_out, finished = threading.Event(), threading.Event()
    logfile = open(log, "w") if log is not None else None
    try:
        p = subprocess.Popen(
            cmd,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            bufsize=1,
            env=child_env() if env is None else env,
            start_new_session=True,
            errors="replace",
            cwd=cwd,
        )
        timer = None
        if timeout:
            stop = _stopper(p, finished)

            def on_timeout():
                timed_out.set()
                stop()

            timer = threading.Timer(float(timeout), on_timeout)
            timer.daemon = True
            timer.start()
        try:
            for line in p.stdout:
                line = line.rstrip("\n")
                if logfile is not None:
                    logfile.write(line + "\n")
                    logfile.flush()
                tail.append(line)
                if on_line is not None:
                    on_line(line)
        except KeyboardInterrupt:
            os.killpg(p.pid, signal.SIGTERM)
            raise
        finally:
            finished.set()
            p.stdout.close()
            if timer is not None:
                timer.cancel()
            _, status, usage = os.wait4(p.pid, 0)
            p.returncode = os.waitstatus_to_exitcode(status)
    finally:
        if logfile is not None:
            logfile.close()
    return ChildRun(
        command=cmd,
        returncode=p.returncode,
        started=t0,
        wall_s=time.time() - t0,
        cpu_s=usage.ru_utime + usage.ru_stime,
        peak_memory_mb=memory.rusage_peak_mb(usage),
        load_average=[load0, os.getloadavg()[0]],
        timed_out=timed_out.is_set(),
        tail=list(tail),
    )
