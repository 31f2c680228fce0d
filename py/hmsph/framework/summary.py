"""The summary of a run (``summary.json``): the keys both models write, and its JSON I/O.

Every run, SPH (:func:`hmsph.runs.summary`) or DEM (:func:`hmsph.dem.summary`), writes
the keys of :data:`SCHEMA`, in this order, with values of these types; then its own:
the SPH runs ``full_fractures``, ``parameters`` and ``sph``, the DEM runs
``broken_bonds`` and ``dem``; ``measures`` are :func:`hmsph.analysis.crack_measures`.
:mod:`hmsph.compare` and ``scripts/thickness_study.py`` read them.

Units: SI (seconds, metres), memory in MB; shrinkages are volumetric strains
(negative)."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

from hmsph.framework import memory

__all__ = ["MODELS", "SCHEMA", "shared", "problems", "check", "plain", "save", "load", "commit"]

#: The models that write summaries.
MODELS = ("SPH", "DEM")

#: The keys every summary has, and the types of their values.
SCHEMA = {
    "model": str,  # "SPH" or "DEM"
    "sample": dict,  # kind, dims_m, spacing_m, footprint_m, counts, ...
    "particles": int,  # real (free) particles
    "fixed_particles": int,  # the fixed base
    "interactions": int,  # real interactions at the end
    "time_steps": int,
    "dt_s": float,  # mean time step [s]
    "simulated_time_s": float,  # [s]
    "wall_time_s": float,  # wall time of the run loop [s]
    "peak_memory_mb": float,  # peak resident memory of the run's process [MB]
    "first_crack_shrinkage": (float, type(None)),  # None: it never cracked
    "final_shrinkage": float,
    "measures": dict,  # hmsph.analysis.crack_measures
}


def shared(
    *,
    model: str,
    sample: dict,
    particles: int,
    fixed_particles: int,
    interactions: int,
    time_steps: int,
    dt_s: float,
    simulated_time_s: float,
    wall_time_s: float,
    first_crack_shrinkage,
    final_shrinkage: float,
) -> dict:
    """The shared keys of a summary, up to ``final_shrinkage`` (the model adds its own
    count, ``measures`` and its details after them), with ``peak_memory_mb`` of this
    process now. Values are made plain ints and floats."""
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    return {
        "model": model,
        "sample": sample,
        "particles": int(particles),
        "fixed_particles": int(fixed_particles),
        "interactions": int(interactions),
        "time_steps": int(time_steps),
        "dt_s": float(dt_s),
        "simulated_time_s": float(simulated_time_s),
        "wall_time_s": float(wall_time_s),
        "peak_memory_mb": memory.peak_memory_mb(),
        "first_crack_shrinkage": None if first_crack_shrinkage is None else float(first_crack_shrinkage),
        "final_shrinkage": float(final_shrinkage),
    }


def problems(summary: dict) -> list:
    """What makes ``summary`` miss the schema: one line per missing key or value of the
    wrong type (an int is not a float here, a bool is not an int); [] when it fits."""
    out = []
    for key, types in SCHEMA.items():
        if key not in summary:
            out.append(f"{key}: missing")
            continue
        v = summary[key]
        if isinstance(v, bool) or not isinstance(v, types):
            out.append(f"{key}: {type(v).__name__} {v!r}, not {getattr(types, '__name__', types)}")
    if summary.get("model") not in MODELS and "model" in summary:
        out.append(f"model: {summary['model']!r}, not one of {MODELS}")
    return out


def check(summary: dict) -> dict:
    """``summary`` if it fits :data:`SCHEMA`, else ValueError naming the keys."""
    found = problems(summary)
    if found:
        raise ValueError("summary does not fit the schema: " + "; ".join(found))
    return summary


def plain(obj):
    """Convert numpy scalars/arrays to plain Python, NaN/inf to None (JSON-ready)."""
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        f = float(obj)
        return f if math.isfinite(f) else None
    return obj


def save(summary: dict, path) -> Path:
    """Write a summary (or any JSON document) to ``path``: numpy values made plain, NaN
    as null, indented; the folder is created if needed. Returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(plain(summary), indent=2, allow_nan=False) + "\n")
    return path


def load(path) -> dict:
    """Read a summary written by :func:`save`."""
    return json.loads(Path(path).read_text())


def commit(path) -> str:
    """The commit of the git checkout that holds ``path`` (short form), with '+changes'
    when its tracked files differ from it; 'unknown (not a git checkout)' when there is
    none (or no git). What a table, figure or benchmark record says it came from."""

    def git(*args):
        return subprocess.run(
            ["git", "-C", str(path), *args], capture_output=True, text=True, check=True
        ).stdout.strip()

    try:
        head = git("rev-parse", "--short", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.CalledProcessError):
        return "unknown (not a git checkout)"
    return head + ("+changes" if dirty else "")


def statements(verdicts, out=sys.stdout) -> tuple[list, bool]:
    """A study script's statements: ``verdicts`` are (statement, passed, measured) triples.
    Prints each as 'passed: ...' or 'FAILED: ...' with what was measured, and returns them
    as a list of {statement, passed, measured} for its results.json, and whether all passed."""
    records = []
    for text, ok, measured in verdicts:
        print(f"{'passed' if ok else 'FAILED'}: {text}: {measured}", file=out)
        records.append({"statement": text, "passed": bool(ok), "measured": measured})
    return records, all(r["passed"] for r in records)
