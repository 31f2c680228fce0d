"""Memory: resident now and at the peak, of this process, and the peak of a finished child
process (from its rusage)."""

from __future__ import annotations

import resource

__all__ = ["resident_kb", "resident_mb", "peak_rss_kb", "peak_memory_mb", "rusage_peak_mb"]


def resident_kb() -> int | None:
    """Resident memory of this process now [kB] (``/proc/self/statm``, Linux; ``None``
    where there is no such file)."""
    try:
        with open("/proc/self/statm") as f:
            pages = int(f.read().split()[1])
    except (OSError, IndexError, ValueError):
        return None
    return pages * (resource.getpagesize() // 1024)


def resident_mb() -> float | None:
    """Resident memory of this process now [MB] (:func:`resident_kb` / 1024)."""
    kb = resident_kb()
    return None if kb is None else kb / 1024.0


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
