"""OpenMP threads of a run. YADE fixes its thread count at start-up (``yade -jN``):
a run that wants more threads than YADE has restarts YADE once, with -jN and the same
arguments. The environment variable :data:`RESTART_ENV` marks the restarted process
(so it never restarts again); the child runs hmsph starts get an environment without
it."""

from __future__ import annotations

import os
import sys

__all__ = ["RESTART_ENV", "requested", "restart", "ensure"]

#: Set in the environment of a YADE that was restarted for more threads.
RESTART_ENV = "HMSPH_THREADS_RESTART"


def _yade_opts():
    """YADE's parsed command line (``yade.runtime.opts``), or None outside YADE."""
    try:
        import yade.runtime as rt
    except ImportError:
        return None
    return getattr(rt, "opts", None)


def requested(option, default: int | None = None) -> int | None:
    """The threads a run asks for: ``option`` (the run's --threads) if given; else None
    when YADE was started with -j/--cores, in a yade-batch job or outside YADE (use
    what YADE has); else ``default``."""
    if option is not None:
        return int(option)
    opts = _yade_opts()
    if opts is None or getattr(opts, "threads", None) or getattr(opts, "cores", None):
        return None
    if os.environ.get("YADE_BATCH"):
        return None
    return default


def restart(n: int) -> bool:
    """Replace this YADE process by ``yade -jN <same arguments>`` (``os.execv``, does
    not return). Returns False, doing nothing, when it cannot: not a top-level
    ``yade script.py`` run, already restarted once (:data:`RESTART_ENV`), or a
    yade-batch job (yade-batch gives the threads)."""
    argv = getattr(sys, "yade_argv", None)
    if not argv or os.environ.get(RESTART_ENV) or os.environ.get("YADE_BATCH"):
        return False
    opts = _yade_opts()
    try:
        at = argv.index(opts.script)
    except (AttributeError, ValueError):
        return False
    new = [sys.executable, argv[0]] + argv[1:at] + [f"-j{int(n)}"] + argv[at:]
    os.environ[RESTART_ENV] = "1"
    print(f"hmsph: restarting YADE with -j{int(n)} (--threads {int(n)})", file=sys.stderr, flush=True)
    sys.stdout.flush()
    os.execv(sys.executable, new)
    return False  # pragma: no cover - execv does not return


def ensure(n: int | None) -> bool:
    """True when YADE runs with at least ``n`` threads (or ``n`` is None); else
    :func:`restart` (which does not return), or False when YADE cannot be restarted."""
    if n is None:
        return True
    from yade import O

    if int(n) <= O.numThreads:
        return True
    return restart(n)
