"""Peak memory: of this process, and of a finished child process (from its rusage)."""

from __future__ import annotations

import resource

__all__ = ["peak_rss_kb", "peak_memory_mb", "rusage_peak_mb"]


def peak_rss_kb() -> int:
    """Peak resident memory of this process [kB] (ru_maxrss, Linux)."""
    return int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)


def peak_memory_mb() -> float:
    """Peak resident memory of this process [MB] (ru_maxrss / 1024)."""
    return peak_rss_kb() / 1024.0


def rusage_peak_mb(usage) -> float:
    """Peak resident memory [MB] of the process a ``resource.struct_rusage`` belongs to
    (e.g. a child's, from ``os.wait4``)."""
    return usage.ru_maxrss / 1024.0
