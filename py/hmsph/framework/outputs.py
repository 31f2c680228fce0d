"""Output folders of the runs: the default folder names and the one batch-folder policy.

Policy: a run writes to its ``--out`` folder; without one, to its default folder
(``out/<name>-h<h>-dx<dx>``, lengths in mm, or a fixed one such as
``out/dem_werribee``); in a yade-batch job whose table does not set ``out``, the
line's description is appended to the default folder, ``<default>-<description>``, so
that the lines of a batch do not overwrite each other."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hmsph.framework import batch

__all__ = ["ROOT", "batch_folder", "run_folder", "make", "study_parser", "study_runs", "read_vtk_frame"]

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


def study_parser(prog: str, description: str, out: str, kind: str, threads: int) -> argparse.ArgumentParser:
    """The command line a study script shares with the others: ``--out`` (default ``out``),
    ``--thickness`` and ``--spacing`` of its ``kind`` of sample [mm] (16 and 2 by default),
    ``--threads`` of its runs and ``--from-outputs`` (analyse earlier runs, run nothing).
    The script adds its own options to the parser it returns."""
    p = argparse.ArgumentParser(prog=prog, description=description)
    p.add_argument("--out", default=out, help="output folder (default %(default)s)")
    p.add_argument("--thickness", type=float, default=16, help=f"{kind} thickness [mm] (default %(default)g)")
    p.add_argument("--spacing", type=float, default=2, help="particle spacing [mm] (default %(default)g)")
    p.add_argument(
        "--threads", type=int, default=threads, help="OpenMP threads of the runs (default %(default)d)"
    )
    p.add_argument("--from-outputs", action="store_true", help="analyse the runs in --out, run nothing")
    return p


def study_runs(prog: str, cases, out: Path, from_outputs: bool, run, analyse, marker: str = "summary.json"):
    """A study script's cases, each in its folder ``out/<case>``: ``run(case, folder)`` it
    (unless ``from_outputs``), then ``analyse(folder)``. Returns {case: analysis}, or None,
    with a message naming the folder, when a case has no run there (no ``marker`` file)."""
    res = {}
    for case in cases:
        folder = Path(out) / case
        if not from_outputs:
            run(case, folder)
        if not (folder / marker).exists():
            print(f"{prog}: no run in {folder} (run without --from-outputs)", file=sys.stderr)
            return None
        res[case] = analyse(folder)
    return res


def read_vtk_frame(path, names=()) -> dict:
    """One frame of a run's VTK series (a ``.vtu`` of SphVtkRecorder), every particle, in
    the names of its fields.npz: ``pos``, ``refPos`` (pos less displacement),
    ``isBoundary``, and each point array of ``names`` as it is stored (a tensor as 9
    columns)."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    grid = reader.GetOutput()
    data = grid.GetPointData()
    pos = vtk_to_numpy(grid.GetPoints().GetData())
    out = {
        "pos": pos,
        "refPos": pos - vtk_to_numpy(data.GetArray("displacement")),
        "isBoundary": vtk_to_numpy(data.GetArray("boundary")) != 0,
    }
    out.update({name: vtk_to_numpy(data.GetArray(name)) for name in names})
    return out
