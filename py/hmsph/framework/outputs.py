"""Output folders of the runs: the default folder names and the one batch-folder policy.

Policy: a run writes to its ``--out`` folder; without one, to its default folder
(``out/<name>-h<h>-dx<dx>``, lengths in mm, or a fixed one such as
``out/dem_werribee``); in a yade-batch job whose table does not set ``out``, the
line's description is appended to the default folder, ``<default>-<description>``, so
that the lines of a batch do not overwrite each other."""

from __future__ import annotations

from pathlib import Path

from hmsph.framework import batch

__all__ = ["ROOT", "batch_folder", "run_folder", "make"]

#: Where the default folders go, relative to the working directory.
ROOT = Path("out")


def batch_folder(folder) -> str:
    """``folder`` with the yade-batch line's description appended
    (``<folder>-<description>``); ``folder`` itself outside a batch."""
    desc = batch.description()
    return f"{folder}-{desc}" if desc else str(folder)


def run_folder(name: str, thickness: float, spacing: float) -> str:
    """The default folder of a run, ``out/<name>-h<thickness>-dx<spacing>`` (thickness
    and spacing given in metres, written in mm), under :func:`batch_folder`."""
    return batch_folder(ROOT / f"{name}-h{thickness * 1e3:g}-dx{spacing * 1e3:g}")


def make(folder) -> Path:
    """Create ``folder`` (and its parents) if needed; returns it as a Path."""
    path = Path(folder)
    path.mkdir(parents=True, exist_ok=True)
    return path
