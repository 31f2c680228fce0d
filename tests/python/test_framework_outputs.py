"""hmsph.framework.outputs and .batch without YADE: the default folders and the one
batch-folder policy (a fake yade module holds the job's tags)."""
import sys
import types
from pathlib import Path

import pytest

from hmsph import runs
from hmsph.framework import batch, outputs


class Tags(dict):
    def keys(self):
        return list(super().keys())


@pytest.fixture
def job(monkeypatch):
    """A yade-batch job whose table line has these tags."""

    def make(**tags):
        yade = types.ModuleType("yade")
        yade.O = types.SimpleNamespace(tags=Tags(tags))
        monkeypatch.setitem(sys.modules, "yade", yade)
        monkeypatch.setenv("YADE_BATCH", "bars.table")

    return make


def test_outside_a_batch(monkeypatch):
    monkeypatch.delenv("YADE_BATCH", raising=False)
    assert not batch.in_batch()
    assert batch.description() == "" and batch.table_columns() == set()
    assert outputs.run_folder("werribee", 0.008, 0.002) == str(Path("out") / "werribee-h8-dx2")
    assert outputs.run_folder("compare", 0.012, 0.0014) == str(Path("out") / "compare-h12-dx1.4")
    assert outputs.batch_folder("out/dem_werribee") == "out/dem_werribee"


def test_a_batch_line_gets_its_own_folder(job):
    job(description="h8", params="thickness=8,spacing=2")
    assert batch.description() == "h8"
    assert batch.table_columns() == {"thickness", "spacing"}
    assert outputs.run_folder("werribee", 0.008, 0.002) == str(Path("out") / "werribee-h8-dx2-h8")
    assert outputs.batch_folder("out/dem_werribee") == "out/dem_werribee-h8"
    # the SPH runs take their default folder from the same policy
    assert runs.default_out("bar", {"thickness": 0.008, "spacing": 0.002}).endswith("werribee-h8-dx2-h8")


def test_description_is_made_safe_for_a_folder(job):
    job(description="thickness=8/spacing 2")
    assert batch.description() == "thickness=8_spacing_2"
    job()  # no description: the plain default folder
    assert outputs.batch_folder("out/x") == "out/x"


def test_make_creates_parents(tmp_path):
    p = outputs.make(tmp_path / "a" / "b")
    assert p.is_dir() and outputs.make(p) == p


def test_table_defaults_in_si(job, monkeypatch):
    job(description="h12", params="thickness=12,gwc=70")
    yade = sys.modules["yade"]
    read = []
    yade.params = types.SimpleNamespace()
    yade.utils = types.SimpleNamespace(
        readParamsFromTable=lambda **kw: read.append(kw)
        or setattr(yade.params, "table", types.SimpleNamespace(**dict(kw, thickness=12.0, gwc=70.0)))
    )
    got = batch.table_defaults({"thickness": 0.008, "gwc": 80.0, "out": None}, ("thickness",))
    # the table is read once, with the defaults in mm (None left out), any column allowed
    assert read == [{"noTableOk": True, "unknownOk": True, "thickness": 8.0, "gwc": 80.0}]
    assert got == {"thickness": pytest.approx(0.012), "gwc": 70.0}
    monkeypatch.delenv("YADE_BATCH")
    del yade.params.table
    assert batch.table_defaults({"thickness": 0.008}, ("thickness",)) == {}


def test_a_study_scripts_shared_options_and_its_own():
    from hmsph.framework import outputs

    p = outputs.study_parser("s.py", "A study.", "out/s", "disc", threads=1)
    p.add_argument("--frames", type=int, default=10)
    a = p.parse_args([])
    assert (a.out, a.thickness, a.spacing, a.threads, a.from_outputs, a.frames) == (
        "out/s",
        16,
        2,
        1,
        False,
        10,
    )
    a = p.parse_args(["--thickness", "8", "--threads", "2", "--from-outputs", "--out", "x"])
    assert (a.out, a.thickness, a.threads, a.from_outputs) == ("x", 8.0, 2, True)
    assert "disc thickness [mm]" in p.format_help()


def test_study_runs_run_and_analyse_each_case_or_name_the_folder_without_a_run(tmp_path, capsys):
    from hmsph.framework import outputs

    ran = []

    def run(case, folder):
        ran.append(case)
        folder.mkdir(parents=True)
        (folder / "summary.json").write_text(case)

    def analyse(folder):
        return (folder / "summary.json").read_text().upper()

    res = outputs.study_runs("s", ["a", "b"], tmp_path, False, run, analyse)
    assert res == {"a": "A", "b": "B"} and ran == ["a", "b"]
    # from the outputs: nothing runs, the same analyses
    assert outputs.study_runs("s", ["a", "b"], tmp_path, True, run, analyse) == res and ran == ["a", "b"]
    # a case without a run there (no marker file): None, and a message naming its folder
    assert outputs.study_runs("s", ["a", "c"], tmp_path, True, run, analyse) is None
    assert f"s: no run in {tmp_path / 'c'} (run without --from-outputs)" in capsys.readouterr().err
    assert outputs.study_runs("s", ["a"], tmp_path, True, run, analyse, marker="base.json") is None


def test_a_vtk_frame_reads_with_the_names_of_the_fields(tmp_path):
    import numpy as np
    import vtk
    from vtk.util.numpy_support import numpy_to_vtk

    from hmsph.framework import outputs

    pos = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]])
    grid = vtk.vtkUnstructuredGrid()
    points = vtk.vtkPoints()
    points.SetData(numpy_to_vtk(pos, deep=True))
    grid.SetPoints(points)
    for name, values in (
        ("displacement", np.array([[0.1, 0.0, 0.0], [0.0, 0.2, 0.0]])),
        ("boundary", np.array([1, 0], np.int32)),
        ("stress", np.arange(18.0).reshape(2, 9)),
    ):
        a = numpy_to_vtk(values, deep=True)
        a.SetName(name)
        grid.GetPointData().AddArray(a)
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetFileName(str(tmp_path / "f.vtu"))
    w.SetInputData(grid)
    w.Write()
    f = outputs.read_vtk_frame(tmp_path / "f.vtu", ("stress",))
    assert np.array_equal(f["pos"], pos)
    assert np.allclose(f["refPos"], [[-0.1, 0.0, 0.0], [1.0, 1.8, 3.0]])
    assert f["isBoundary"].tolist() == [True, False]
    assert f["stress"].shape == (2, 9) and f["stress"][1, 8] == 17.0
