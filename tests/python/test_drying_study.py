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


def clock_row(count, spacing, places=None, first_h=0.12):
    places = [20.0 * (k + 1) for k in range(count)] if places is None else places
    return {
        "transverse_cracks": count,
        "transverse_spacing_mm": spacing,
        "spacing_mm": 2.0,
        "crack_positions_mm": places,
        "drying": {"first_crack_drying_time_h": first_h},
    }


def clock_rows(fast_rows, slow_rows):
    rows = dict(zip(study.clock_cases("0.3"), fast_rows))
    rows.update(zip(study.clock_cases("0.6"), slow_rows))
    return rows


NEED = study.clock_cases("0.3") + study.clock_cases("0.6")


def test_the_clock_keeps_the_cracks_where_they_were_within_one_crack_and_10_percent_of_spacing():
    assert len(study.clock_cases("0.3")) == len(study.clock_cases("0.6")) == len(study.SEEDS) == 3
    fast = [clock_row(3, 24.0), clock_row(2, 30.0), clock_row(2, 25.0)]
    # one field loses a crack (7 -> 6), the spacing grows by 8 % (79/3 -> 85.32/3 mm)
    slow = [clock_row(2, 27.0), clock_row(2, 31.32), clock_row(2, 27.0)]
    v = study.check("drying-clock", clock_rows(fast, slow), NEED)
    assert v["passed"], v["what"]
    assert v["values"]["count_change"] == 1 / 7
    assert abs(v["values"]["spacing_change"] - 0.08) < 1e-12
    assert v["values"]["places"][0] == "[20, 40, 60] -> [20, 40] mm (2 of 2 within 3 mm)"


def test_the_clock_fails_on_two_cracks_more_or_lost_a_spacing_beyond_10_percent_or_a_crack_elsewhere():
    fast = [clock_row(3, 24.0), clock_row(2, 30.0), clock_row(2, 25.0)]
    two_lost = [clock_row(2, 24.0), clock_row(1, 30.0), clock_row(2, 25.0)]
    assert not study.check("drying-clock", clock_rows(fast, two_lost), NEED)["passed"]
    wider = [clock_row(3, 27.0), clock_row(2, 33.6), clock_row(2, 27.88)]  # +12 % (79 -> 88.48 mm)
    v = study.check("drying-clock", clock_rows(fast, wider), NEED)
    assert not v["passed"] and abs(v["values"]["spacing_change"] - 0.12) < 1e-9
    moved = [clock_row(3, 24.0), clock_row(2, 30.0, places=[20.0, 43.5]), clock_row(2, 25.0)]  # 3.5 mm off
    v = study.check("drying-clock", clock_rows(fast, moved), NEED)
    assert not v["passed"] and "1 of 2 within 3 mm" in v["values"]["places"][1]
    unknown = [clock_row(3, 24.0), clock_row(2, 30.0), {**clock_row(2, 25.0), "crack_positions_mm": None}]
    v = study.check("drying-clock", clock_rows(fast, unknown), NEED)
    assert not v["passed"] and "not recorded" in v["values"]["places"][2]


def test_the_thickness_trend_takes_the_three_bars():
    assert study.trends()["drying-thickness"] == ["dry-h8", "dry-h12", "dry-h16"]
    need = study.trends()["drying-thickness-L100"]
    assert need == ["dry-h8-L100", "dry-h12-L100", "dry-h16-L100"]
    counts, spacings = (3, 3, 2), (24, 30, 37)
    rows = {
        c: {"thickness_mm": h, "transverse_cracks": n, "transverse_spacing_mm": x}
        for c, h, n, x in zip(need, (8.0, 12.0, 16.0), counts, spacings)
    }
    assert study.check("drying-thickness", rows, need)["passed"]
    rows["dry-h12-L100"]["transverse_cracks"] = 4  # more cracks in the 12 mm bar than in the 8 mm one
    assert not study.check("drying-thickness", rows, need)["passed"]


def test_cases_without_a_folder_come_from_the_earlier_study(tmp_path):
    import json

    earlier = tmp_path / "earlier.json"
    previous = [{"case": "dry-h8", "x": 1}, {"case": "dry-h12-L100", "x": 2}]
    earlier.write_text(json.dumps({"commit": "abc1234", "rows": previous}))
    cases = study.cases()
    now = {"dry-h12-L100": {"case": "dry-h12-L100", "x": 3}}
    rows = study.with_previous(now, cases, earlier, failed=[])
    assert rows["dry-h12-L100"] == {"case": "dry-h12-L100", "x": 3}  # this run's row wins
    assert rows["dry-h8"] == {"case": "dry-h8", "x": 1, "from_results": "abc1234"}
    assert list(rows) == [c for c in cases if c in rows]  # in the cases' order
    # a row that came from a still earlier study keeps that study's commit
    previous.append({"case": "dry-h16", "x": 4, "from_results": "0123abc"})
    earlier.write_text(json.dumps({"commit": "abc1234", "rows": previous}))
    assert study.with_previous(now, cases, earlier, failed=[])["dry-h16"]["from_results"] == "0123abc"
    # a case that failed now is not replaced by its earlier row
    assert "dry-h8" not in study.with_previous(now, cases, earlier, failed=["dry-h8"])


def test_every_dried_bar_names_the_mechanical_time_its_recorded_results_ran_at():
    # the bar's default ramp is not the drying study's clock: each bar case gives its own,
    # 0.3 s but for the finer clock, as its recorded results ran
    import json

    cases = study.cases()
    recorded = {r["case"]: r for r in json.loads(study.PREVIOUS_RESULTS.read_text())["rows"]}
    bars = [name for name, (kind, _) in cases.items() if kind == "bar"]
    assert len(bars) == 11 and all(name in recorded for name in bars)
    for name in bars:
        assert recorded[name]["duration_s"] == cases[name][1]["duration"], name
    assert {cases[name][1]["duration"] for name in bars} == {0.3, 0.6}
