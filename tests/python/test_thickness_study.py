"""scripts/thickness_study.py without running YADE: case names, the result rows, the
table and the figure from fake summaries, the commands of a dry run."""
import importlib.util
import json
from pathlib import Path

import matplotlib.image as mpimg
import pytest
from fake_runs import fake_summary

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("thickness_study", ROOT / "scripts" / "thickness_study.py")
study = importlib.util.module_from_spec(spec)
spec.loader.exec_module(study)


def test_parse_case():
    assert study.parse_case("bar-h12", 2.0) == ("bar", 12.0, 2.0)
    assert study.parse_case("disc-h4", 1.5) == ("disc", 4.0, 1.5)
    assert study.parse_case("bar-h16-dx1.4", 2.0) == ("bar", 16.0, 1.4)
    for bad in ("cube-h4", "bar-12", "bar-hx", "bar-h16-s1.4"):
        with pytest.raises(ValueError):
            study.parse_case(bad, 2.0)


def test_rows_table_and_figure(tmp_path):
    rows = [
        study.row(f"{k}-h{h}", k, float(h), 2.0, fake_summary(k, h, n))
        for k, h, n in (
            ("bar", 8, 12),
            ("bar", 12, 9),
            ("bar", 16, 7),
            ("disc", 4, 20),
            ("disc", 8, 14),
            ("disc", 16, 9),
        )
    ]
    assert rows[0]["transverse_spacing_mm"] == pytest.approx(250 / 13)
    assert rows[0]["area_per_length_mm"] == pytest.approx(1e3 * 0.0075 / 0.36)
    text = study.table(rows)
    assert text.count("\n") == len(rows) + 1 and "bar-h12" in text
    png = tmp_path / "fig.png"
    study.plot(rows, png)
    assert mpimg.imread(str(png)).shape[:2] == (400, 1000)


def test_dry_run_and_existing_results(tmp_path, capsys):
    assert study.main(["--dry-run", "--cases", "bar-h8", "disc-h16", "--yade", "yade-x"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("yade-x -n -x ") and "werribee.py --thickness 8 --spacing 2" in out[0]
    assert "disc.py --thickness 16" in out[1]
    # cases with a summary are read, not run
    for case, (k, h, n) in {"bar-h8": ("bar", 8, 12), "bar-h12": ("bar", 12, 9)}.items():
        (tmp_path / case).mkdir()
        (tmp_path / case / "summary.json").write_text(json.dumps(fake_summary(k, h, n)))
    assert study.main(["--cases", "bar-h8", "bar-h12", "--out", str(tmp_path), "--yade", "false"]) == 0
    assert len(json.loads((tmp_path / "results.json").read_text())) == 2
    assert (tmp_path / "thickness_study.png").is_file()


def test_spacing_study_series_and_figure(tmp_path):
    rows = [
        study.row(c, "bar", 16.0, dx, fake_summary("bar", 16, n))
        for c, dx, n in (("bar-h16-dx1.4", 1.4, 9), ("bar-h16", 2.0, 8), ("bar-h16-dx1.0", 1.0, 10))
    ]
    rows.append(study.row("bar-h8", "bar", 8.0, 2.0, fake_summary("bar", 8, 12)))
    h, series = study.spacing_series(rows)
    assert h == 16.0
    assert [r["spacing_mm"] for r in series] == [2.0, 1.4, 1.0]  # coarse to fine
    assert [r["transverse_cracks"] for r in series] == [8, 9, 10]
    png = tmp_path / "spacing.png"
    assert study.plot_spacing(rows, png)
    assert mpimg.imread(str(png)).shape[:2] == (400, 1000)
    # one spacing per thickness: no spacing study, no figure
    assert study.spacing_series(rows[1:2] + rows[3:]) == (None, [])
    assert not study.plot_spacing(rows[3:], tmp_path / "none.png") and not (tmp_path / "none.png").exists()


def test_include_earlier_rows(tmp_path, capsys):
    earlier = [
        study.row(c, "bar", 16.0, dx, fake_summary("bar", 16, n))
        for c, dx, n in (("bar-h16", 2.0, 8), ("bar-h16-dx1.4", 1.4, 9))
    ]
    (tmp_path / "earlier.json").write_text(json.dumps(earlier))
    # bar-h16-dx1.4 is read now (its summary exists) and replaces the included row; bar-h16 is kept
    (tmp_path / "bar-h16-dx1.4").mkdir()
    (tmp_path / "bar-h16-dx1.4" / "summary.json").write_text(json.dumps(fake_summary("bar", 16, 11)))
    argv = [
        "--cases",
        "bar-h16-dx1.4",
        "--out",
        str(tmp_path),
        "--yade",
        "false",
        "--include",
        str(tmp_path / "earlier.json"),
    ]
    assert study.main(argv) == 0
    rows = json.loads((tmp_path / "results.json").read_text())
    assert [(r["case"], r["transverse_cracks"]) for r in rows] == [("bar-h16", 8), ("bar-h16-dx1.4", 11)]
    assert (tmp_path / "spacing_study.png").is_file()
    # a file that is not a results.json, or a row that lacks a measure: an error naming the file
    (tmp_path / "bad.json").write_text(json.dumps({"case": "bar-h16"}))
    del earlier[0]["cif"]
    (tmp_path / "short.json").write_text(json.dumps(earlier))
    for bad, words in (
        ("bad.json", "not a results.json"),
        ("short.json", "lacks cif"),
        ("missing.json", "cannot read"),
    ):
        with pytest.raises(SystemExit):
            study.main(argv[:-1] + [str(tmp_path / bad)])
        err = capsys.readouterr().err
        assert bad in err and words in err


def test_failed_case_sets_exit_status(tmp_path, capsys):
    (tmp_path / "bar-h8").mkdir()
    (tmp_path / "bar-h8" / "summary.json").write_text(json.dumps(fake_summary("bar", 8, 12)))
    # bar-h12 has no summary, so it is run, with a YADE command that fails
    assert study.main(["--cases", "bar-h8", "bar-h12", "--out", str(tmp_path), "--yade", "false"]) == 1
    assert [r["case"] for r in json.loads((tmp_path / "results.json").read_text())] == ["bar-h8"]
    assert "failed, not in the table: bar-h12" in capsys.readouterr().err
