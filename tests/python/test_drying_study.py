"""scripts/drying_study.py without running YADE: the verdicts of its own trends on rows
that satisfy them and on rows that break them."""
import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("drying_study", ROOT / "scripts" / "drying_study.py")
study = importlib.util.module_from_spec(spec)
spec.loader.exec_module(study)


def row(first_depth, depth, spacing=2.0):
    hours = [4.0 * k / (len(depth) - 1) for k in range(len(depth))]
    return {
        "spacing_mm": spacing,
        "drying": {"first_crack_depth_mm": first_depth},
        "history": {"drying_time_h": hours, "crack_depth_mm": depth},
    }


CASES = ["dry-h8", "dry-h8-L100", "dry-h16-L100"]


def test_the_first_crack_must_be_in_the_top_layer():
    rows = {c: row(0.0, [0, 2, 4, 6, 8]) for c in CASES}
    assert study.check("drying-top-first", rows, CASES)["passed"]
    rows["dry-h8-L100"] = row(2.0, [0, 2, 4, 6, 8])  # one layer down
    assert not study.check("drying-top-first", rows, CASES)["passed"]
    rows["dry-h8-L100"] = row(None, [0, 0, 0, 0, 0])  # no crack at all
    assert not study.check("drying-top-first", rows, CASES)["passed"]


def test_the_cracks_must_deepen_and_never_close_up():
    rows = {c: row(0.0, [0, 2, 2, 6, 6]) for c in CASES}
    v = study.check("drying-deepening", rows, CASES)
    assert v["passed"]
    expected = {"first_mm": 2, "first_h": 1.0, "end_mm": 6, "end_reached_h": 3.0, "monotone": True}
    assert v["values"]["dry-h8"] == expected
    rows["dry-h16-L100"] = row(0.0, [0, 4, 2, 4, 6])  # shallower again for a while
    assert not study.check("drying-deepening", rows, CASES)["passed"]
    rows["dry-h16-L100"] = row(0.0, [0, 4, 4, 4, 4])  # through at once: no deepening
    assert not study.check("drying-deepening", rows, CASES)["passed"]
    rows["dry-h16-L100"] = row(None, [0, 0, 0, 0, 0])  # no crack at the top
    assert not study.check("drying-deepening", rows, CASES)["passed"]
