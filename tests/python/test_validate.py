"""scripts/validate.py without running YADE: each trend's verdict on rows that satisfy it
and on rows that break it by a known margin, and the exit codes from fake summaries."""
import importlib.util
import json
from pathlib import Path

import pytest
from fake_runs import fake_summary

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("validate", ROOT / "scripts" / "validate.py")
validate = importlib.util.module_from_spec(spec)
spec.loader.exec_module(validate)


def rows(spec):
    return {
        c: validate.row(c, k, {"thickness": h}, fake_summary(k, h, n, **kw))
        for c, (k, h, n, kw) in spec.items()
    }


def test_bar_thickness_trend_passes_when_counts_fall_and_spacing_grows():
    r = rows({"b8": ("bar", 8, 11, {}), "b12": ("bar", 12, 9, {}), "b16": ("bar", 16, 8, {})})
    assert validate.check("bar-thickness", r, ["b16", "b8", "b12"])["passed"]
    # a count that grows from 12 to 16 mm fails it
    r = rows({"b8": ("bar", 8, 11, {}), "b12": ("bar", 12, 8, {}), "b16": ("bar", 16, 9, {})})
    v = validate.check("bar-thickness", r, ["b8", "b12", "b16"])
    assert not v["passed"] and "[11, 8, 9]" in v["what"]


def test_disc_trend_needs_falling_density_and_cracks_at_every_thickness():
    spec = {
        "d4": ("disc", 4, 20, {"cif": 0.3}),
        "d8": ("disc", 8, 14, {"cif": 0.2}),
        "d16": ("disc", 16, 9, {"cif": 0.1}),
    }
    assert validate.check("disc-thickness", rows(spec), ["d4", "d8", "d16"])["passed"]
    spec["d16"] = ("disc", 16, 0, {"cif": 0.0, "length": 0.0})  # the thick disc's top left uncracked
    assert not validate.check("disc-thickness", rows(spec), ["d4", "d8", "d16"])["passed"]


def test_fine_disc_trend_also_asks_for_polygons():
    spec = {
        "d4": ("disc", 4, 20, {"cif": 0.3}),
        "d8": ("disc", 8, 14, {"cif": 0.2}),
        "d16": ("disc", 16, 9, {"cif": 0.1}),
    }
    r = rows(spec)
    for x, degrees, clods in zip(r.values(), ({"3": 6, "4": 2}, {"3": 2, "4": 2}, {"3": 3}), (9, 4, 3)):
        x["junction_degrees"], x["clods"] = degrees, clods
    v = validate.check("disc-thickness-dx1", r, ["d4", "d8", "d16"])
    assert v["passed"] and "[0.75, 0.50, 1.00]" in v["what"]
    r["d8"]["junction_degrees"] = {"3": 2, "4": 2, "5": 1}  # 40 % of degree 3
    assert not validate.check("disc-thickness-dx1", r, ["d4", "d8", "d16"])["passed"]
    r["d8"]["junction_degrees"], r["d16"]["clods"] = {"3": 2}, 2  # two clods: a disc cut in two
    assert not validate.check("disc-thickness-dx1", r, ["d4", "d8", "d16"])["passed"]
    r["d16"]["clods"], r["d16"]["junction_degrees"] = 5, None  # cells but no junction measured
    assert not validate.check("disc-thickness-dx1", r, ["d4", "d8", "d16"])["passed"]


@pytest.mark.parametrize("trend", ["rate", "rate-slower", "rate-slowest"])
@pytest.mark.parametrize(
    "slow, passed",
    [((9, 7, 9), True), ((10, 7, 9), True), ((7, 9, 11), True), ((10, 8, 10), False), ((8, 6, 8), False)],
)
def test_rate_trends_compare_the_means_over_three_strength_fields(trend, slow, passed):
    # 9, 7, 9 cracks at the fast ramp (25 in all): the slow ramp passes when its total is
    # within 10 % of 25, whatever a single field does (7, 9, 11: two cracks off on two
    # fields); 28 (+12 %) and 22 (-12 %) fail
    fast = (9, 7, 9)
    spec = {f"f{k}": ("bar", 8, n, {"spacing_mm": 24.0}) for k, n in enumerate(fast)}
    spec.update({f"s{k}": ("bar", 8, n, {"spacing_mm": 24.0, "duration": 0.6}) for k, n in enumerate(slow)})
    needed = ["f0", "f1", "f2", "s0", "s1", "s2"]
    v = validate.check(trend, rows(spec), needed)
    assert v["passed"] is passed and "[9, 7, 9]" in v["what"] and "8.33" in v["what"]
    # the spacing: a mean 10.5 % wider on the slow ramp fails even with the same counts
    spec.update({f"s{k}": ("bar", 8, n, {"spacing_mm": 26.52, "duration": 0.6}) for k, n in enumerate(fast)})
    assert not validate.check(trend, rows(spec), needed)["passed"]


def test_the_rate_trends_need_three_strength_fields_per_ramp():
    t = validate.trends(False)
    assert t["rate-slowest"] == [
        "bar-h8-ramp1.2",
        "bar-h8-ramp1.2-seed2",
        "bar-h8-ramp1.2-seed3",
        "bar-h8-ramp2.4",
        "bar-h8-ramp2.4-seed2",
        "bar-h8-ramp2.4-seed3",
    ]
    c = validate.cases(False)
    assert all(name in c for name in t["rate"] + t["rate-slower"] + t["rate-slowest"])
    assert c["bar-h8-ramp2.4-seed3"] == ("bar", {"thickness": 8, "duration": 2.4, "seed": 3})


def test_every_bar_case_names_the_ramp_its_recorded_results_ran_at():
    # The bar's default ramp is no longer that of the thickness, lattice, spacing and base
    # cases: each case gives its ramp, and the earlier results (the rows that stand in for
    # cases not run again) ran at the ramp the case gives, 0.3 s where it names no other.
    c = validate.cases(False)
    rows_ = {r["case"]: r for r in json.loads(validate.PREVIOUS.read_text())["rows"]}
    bars = [name for name, (kind, _) in c.items() if kind == "bar"]
    assert all("duration" in c[name][1] for name in bars)
    recorded = [name for name in bars if name in rows_]
    assert len(recorded) >= 35  # all but the cases added since
    for name in recorded:
        assert rows_[name]["duration_s"] == c[name][1]["duration"], name
    assert c["bar-h8"][1]["duration"] == validate.FAST_RAMP == 0.3
    assert c["bar-h8-ramp1.2"][1]["duration"] == 1.2
    assert all(opts["duration"] == 0.3 for _, opts in validate.cases(True).values())


def test_lattice_trend_checks_the_crack_angles():
    # mean |angle| 2.0 and 6.9 (5 % apart), signed means half of them
    r = rows({"a": ("bar", 8, 11, {"angle": 2.0}), "b": ("bar", 8, 11, {"angle": 6.9, "lattice": 45})})
    assert validate.check("lattice", r, ["a", "b"])["passed"]
    r = rows({"a": ("bar", 8, 11, {"angle": 2.0}), "b": ("bar", 8, 11, {"angle": 7.1, "lattice": 45})})
    v = validate.check("lattice", r, ["a", "b"])
    assert not v["passed"] and "7.1" in v["what"]
    # a systematic tilt: signed mean 5.5 degrees at both lattices
    r = rows({"a": ("bar", 8, 11, {"angle": 11.0}), "b": ("bar", 8, 11, {"angle": 11.0, "lattice": 45})})
    assert not validate.check("lattice", r, ["a", "b"])["passed"]


def test_exit_codes_from_existing_summaries(tmp_path):
    out = tmp_path / "v"
    for case, (h, n) in {"bar-h9": (9, 8), "bar-h12": (12, 7), "bar-h15": (15, 6)}.items():
        (out / case).mkdir(parents=True)
        (out / case / "summary.json").write_text(json.dumps(fake_summary("bar", h, n)))
    assert validate.main(["--quick", "--out", str(out), "--yade", "false"]) == 0
    res = json.loads((out / "results.json").read_text())
    assert res["trends"][0]["passed"] and res["commit"]
    assert "passed" in (out / "validation.md").read_text()
    (out / "bar-h15" / "summary.json").write_text(json.dumps(fake_summary("bar", 15, 9)))
    assert validate.main(["--quick", "--out", str(out), "--yade", "false"]) == 1
    (out / "bar-h15" / "summary.json").unlink()
    assert validate.main(["--quick", "--out", str(out), "--yade", "false"]) == 2  # 'false' cannot run it


def test_energy_per_crack_area_counts_transverse_cracks_and_the_parted_base():
    # two cracks 8 mm deep across a 30 mm bar (480 mm^2) and a quarter of the
    # 250 x 30 mm footprint parted (1875 mm^2): 2355 mm^2; G_I = 0.02 N/m
    s = fake_summary("bar", 8, 2)
    s["sample"] = {"dims_m": {"length": 0.25, "width": 0.03, "thickness": 0.008}}
    s["parameters"]["material"] = {"G_I": 0.02}
    s["measures"]["transverse_cracks"] = [{"depth_mean": 0.008}, {"depth_mean": 0.008}]
    s["sph"] = {"dissipated_energy_J": 0.02 * 2355e-6 * 1.5, "bottom_layer": {"parted_fraction": 0.25}}
    e = validate.energy_per_crack_area(s)
    assert e["crack_area_mm2"] == pytest.approx(2355.0)
    assert e["energy_per_area_over_GI"] == pytest.approx(1.5)
    del s["sph"]["bottom_layer"]
    assert validate.energy_per_crack_area(s)["energy_per_area_over_GI"] is None


def test_previous_rows_stand_in_for_missing_cases_and_are_marked(tmp_path):
    out = tmp_path / "v"
    earlier = tmp_path / "earlier.json"
    old = validate.row("bar-h12", "bar", {"thickness": 12}, fake_summary("bar", 12, 7))
    earlier.write_text(json.dumps({"commit": "abc1234", "rows": [old]}))
    for case, (h, n) in {"bar-h9": (9, 8), "bar-h15": (15, 6)}.items():
        (out / case).mkdir(parents=True)
        (out / case / "summary.json").write_text(json.dumps(fake_summary("bar", h, n)))
    # only bar-h9 is asked for; bar-h12 has no folder, its earlier row stands in
    args = ["--quick", "--out", str(out), "--yade", "false", "--cases", "bar-h9"]
    assert validate.main(args + ["--previous", str(earlier)]) == 0
    res = json.loads((out / "results.json").read_text())
    assert [r["case"] for r in res["rows"]] == ["bar-h9", "bar-h12", "bar-h15"]
    assert res["rows"][1]["from_results"] == "abc1234" and res["trends"][0]["passed"]
    assert "| bar-h12* |" in (out / "validation.md").read_text()
    # --quick takes no earlier rows unless asked: the trend then lacks a case
    assert validate.main(args) == 0
    assert json.loads((out / "results.json").read_text())["trends"] == []


def test_the_damping_trends_compare_seed_means_at_the_converged_ramp():
    t, c = validate.trends(False), validate.cases(False)
    assert t["damping-higher"] == [
        "bar-h8-ramp1.2",
        "bar-h8-ramp1.2-seed2",
        "bar-h8-ramp1.2-seed3",
        "bar-h8-ramp1.2-damping0.8",
        "bar-h8-ramp1.2-damping0.8-seed2",
        "bar-h8-ramp1.2-damping0.8-seed3",
    ]
    assert all(name in c for name in t["damping-lower"] + t["damping-higher"])
    seed2 = {"thickness": 8, "duration": 1.2, "damping": 0.3, "seed": 2}
    assert c["bar-h8-ramp1.2-damping0.3-seed2"] == ("bar", seed2)
    assert c["bar-h8-ramp1.2-damping0.8"] == ("bar", {"thickness": 8, "duration": 1.2, "damping": 0.8})
    # 7, 7, 7 at damping 0.6 (21): 8, 7, 8 (23, +9.5 %) passes, 8, 8, 8 (24, +14 %) fails
    for other, passed in (((8, 7, 8), True), ((8, 8, 8), False)):
        spec = {f"f{k}": ("bar", 8, 7, {"spacing_mm": 25.0, "duration": 1.2}) for k in range(3)}
        spec.update(
            {
                f"d{k}": ("bar", 8, n, {"spacing_mm": 25.0, "duration": 1.2, "damping": 0.8})
                for k, n in enumerate(other)
            }
        )
        v = validate.check("damping-higher", rows(spec), ["f0", "f1", "f2", "d0", "d1", "d2"])
        assert v["passed"] is passed and "damping 0.6 -> 0.8 at the 1.2 s ramp" in v["what"], v


def test_the_spacing_trend_compares_the_16_mm_bar_at_two_spacings_over_three_strength_fields():
    assert validate.trends(False)["spacing-h16"] == [
        "bar-h16",
        "bar-h16-seed2",
        "bar-h16-seed3",
        "bar-h16-dx1.4",
        "bar-h16-dx1.4-seed2",
        "bar-h16-dx1.4-seed3",
    ]
    c = validate.cases(False)
    assert c["bar-h16-dx1.4"] == ("bar", {"thickness": 16, "spacing": 1.4, "duration": 0.3})
    assert c["bar-h16-seed3"] == ("bar", {"thickness": 16, "seed": 3, "duration": 0.3})
    assert c["bar-h16-dx1.4-seed3"] == ("bar", {"thickness": 16, "spacing": 1.4, "seed": 3, "duration": 0.3})
    needed = ["c0", "c1", "c2", "f0", "f1", "f2"]
    # the means: 5, 4, 5 cracks (4.67) against 4, 4, 4 is -14 % and passes, 4, 4, 3 (-21 %)
    # fails, though one field goes from 5 to 3 cracks in both
    for fine, passed in (([4, 4, 4], True), ([4, 4, 3], False)):
        spec = {f"c{k}": ("bar", 16, n, {"spacing_mm": 28.5}) for k, n in enumerate([5, 4, 5])}
        spec.update({f"f{k}": ("bar", 16, n, {"spacing_mm": 30.0}) for k, n in enumerate(fine)})
        v = validate.check("spacing-h16", rows(spec), needed)
        assert v["passed"] is passed and "3 strength fields" in v["what"] and "(mean 4.67)" in v["what"], v
    # the mean spacing: 28.5 mm at 2 mm, +12 % passes, +16 % fails
    for spacing, passed in ((32.0, True), (33.0, False)):
        spec = {f"c{k}": ("bar", 16, 5, {"spacing_mm": 28.5}) for k in range(3)}
        spec.update({f"f{k}": ("bar", 16, 5, {"spacing_mm": spacing}) for k in range(3)})
        v = validate.check("spacing-h16", rows(spec), needed)
        assert v["passed"] is passed, v


def test_the_finer_spacing_trend_compares_the_16_mm_bar_at_1_4_and_1_mm():
    assert validate.trends(False)["spacing-h16-fine"] == ["bar-h16-dx1.4", "bar-h16-dx1.0"]
    assert validate.trends(False)["spacing-h16-finest"] == ["bar-h16-dx1.0", "bar-h16-dx0.8"]
    c = validate.cases(False)
    assert c["bar-h16-dx1.0"] == ("bar", {"thickness": 16, "spacing": 1.0, "duration": 0.3})
    assert c["bar-h16-dx0.8"] == ("bar", {"thickness": 16, "spacing": 0.8, "duration": 0.3})
    for count, passed in ((5, True), (4, False)):  # 5 cracks at 1.4 mm: 4 is -20 %
        spec = {
            "coarse": ("bar", 16, 5, {"spacing_mm": 36.5}),
            "fine": ("bar", 16, count, {"spacing_mm": 36.5}),
        }
        v = validate.check("spacing-h16-fine", rows(spec), ["coarse", "fine"])
        assert v["passed"] is passed and f"count 5 -> {count}" in v["what"], v


def test_the_16_mm_rate_pair_is_three_strength_fields_at_dx_1_4():
    assert validate.trends(False)["rate-h16"] == [
        "bar-h16-dx1.4",
        "bar-h16-dx1.4-seed2",
        "bar-h16-dx1.4-seed3",
        "bar-h16-dx1.4-ramp0.6",
        "bar-h16-dx1.4-ramp0.6-seed2",
        "bar-h16-dx1.4-ramp0.6-seed3",
    ]
    opts = {"thickness": 16, "spacing": 1.4, "duration": 0.6}
    assert validate.cases(False)["bar-h16-dx1.4-ramp0.6"] == ("bar", opts)
    assert validate.cases(False)["bar-h16-dx1.4-ramp0.6-seed2"] == ("bar", dict(opts, seed=2))
    assert validate.cases(False)["bar-h16-dx1.4-ramp0.6-seed3"] == ("bar", dict(opts, seed=3))
    seed2 = {"thickness": 16, "spacing": 1.4, "seed": 2, "duration": 0.3}
    assert validate.cases(False)["bar-h16-dx1.4-seed2"] == ("bar", seed2)
    # and from 0.6 s to the default ramp, 1.2 s
    slower = validate.trends(False)["rate-h16-slower"]
    assert slower[:3] == validate.trends(False)["rate-h16"][3:]
    assert slower[3:] == validate.strength_fields("bar-h16-dx1.4-ramp1.2")
    assert slower[4] == "bar-h16-dx1.4-ramp1.2-seed2"
    assert validate.cases(False)["bar-h16-dx1.4-ramp1.2-seed3"] == ("bar", dict(opts, duration=1.2, seed=3))
    assert validate.cases(False)["bar-h16-dx1.4-ramp1.2"] == ("bar", dict(opts, duration=1.2))
    # the mean over the fields: 5 and 4 -> 5 and 5 is 4.5 -> 5.0, +11.1 %, outside 10 %
    spec = {
        "a": ("bar", 16, 5, {"spacing_mm": 30.0}),
        "a2": ("bar", 16, 4, {"spacing_mm": 34.0}),
        "b": ("bar", 16, 5, {"spacing_mm": 30.0, "duration": 0.6}),
        "b2": ("bar", 16, 5, {"spacing_mm": 34.0, "duration": 0.6}),
    }
    v = validate.check("rate-h16", rows(spec), ["a", "a2", "b", "b2"])
    assert v["passed"] is False and "2 strength fields:" in v["what"] and "(11.1 %)" in v["what"], v
    spec["b2"] = ("bar", 16, 4, {"spacing_mm": 34.0, "duration": 0.6})
    v = validate.check("rate-h16", rows(spec), ["a", "a2", "b", "b2"])
    assert v["passed"] is True and "(0.0 %)" in v["what"], v


def test_the_disc_rate_trend_compares_each_disc_at_twice_its_ramp():
    needed = validate.trends(False)["disc-rate"]
    assert needed == validate.DISCS + ["disc-h4-ramp0.2", "disc-h8-ramp0.2", "disc-h16-ramp0.2"]
    assert validate.DISCS == ["disc-h4", "disc-h8", "disc-h16"]
    assert validate.cases(False)["disc-h8-ramp0.2"] == ("disc", {"thickness": 8, "duration": 0.2})
    assert validate.cases(False)["disc-h8"] == ("disc", {"thickness": 8})  # the script's 0.1 s

    def spec(slow_cif, slow_length_8):
        # crack length per area: 0.03 m x n over 3.2e-3 m^2, so 9.375 n 1/m
        return {
            "disc-h4": ("disc", 4, 20, {"cif": 0.30, "duration": 0.1}),
            "disc-h8": ("disc", 8, 10, {"cif": 0.20, "duration": 0.1}),
            "disc-h16": ("disc", 16, 0, {"cif": 0.0, "length": 0.0, "duration": 0.1}),
            "disc-h4-ramp0.2": ("disc", 4, 20, {"cif": 0.30, "duration": 0.2}),
            "disc-h8-ramp0.2": ("disc", 8, 10, {"cif": slow_cif, "length": slow_length_8, "duration": 0.2}),
            "disc-h16-ramp0.2": ("disc", 16, 0, {"cif": 0.0, "length": 0.0, "duration": 0.2}),
        }

    # 8 mm: CIF 0.20 -> 0.219 (+9.5 %), length 0.30 -> 0.327 m (+9 %); the 16 mm top whole at both
    v = validate.check("disc-rate", rows(spec(0.219, 0.327)), needed)
    assert v["passed"], v
    assert "ramp 0.1 -> 0.2 s" in v["what"] and "(0.0 %, 9.0 %, 0.0 %)" in v["what"], v
    # CIF +12.5 % fails it, and so does a length of +12 % with the CIF unchanged
    assert not validate.check("disc-rate", rows(spec(0.225, 0.30)), needed)["passed"]
    assert not validate.check("disc-rate", rows(spec(0.20, 0.336)), needed)["passed"]
    # a 16 mm top that cracks only at the slower ramp is a change no ratio measures: it fails
    r = rows(spec(0.20, 0.30))
    r["disc-h16-ramp0.2"]["cif"] = 0.01
    assert not validate.check("disc-rate", r, needed)["passed"]


def test_report_prints_the_verdicts_and_gives_the_exit_code(capsys):
    ok = {"trend": "a", "passed": True, "what": "fine"}
    bad = {"trend": "b", "passed": False, "what": "off by 12 %"}
    assert validate.report([ok], []) == 0
    assert validate.report([ok, bad], []) == 1
    assert validate.report([ok], ["case-x"]) == 2  # a case that did not run wins over the trends
    out = capsys.readouterr()
    assert "passed: a: fine" in out.out and "FAILED: b: off by 12 %" in out.out
    assert "cases that did not run: case-x" in out.err


def test_the_sliding_trend_asks_each_field_to_slide_more_at_each_slower_ramp():
    needed = validate.trends(False)["sliding-h16-dx2"]
    assert needed == (
        validate.strength_fields("bar-h16")
        + validate.strength_fields("bar-h16-ramp0.6")
        + validate.strength_fields("bar-h16-ramp1.2")
        + validate.strength_fields("bar-h16-ramp2.4")
    )
    # three ramps on two fields: counts (5, 5) -> (3, 2) -> (2, 2)
    spec = {}
    for k, (ramp, counts) in enumerate(((0.3, (5, 5)), (0.6, (3, 2)), (1.2, (2, 2)))):
        for f, n in enumerate(counts):
            spec[f"r{k}f{f}"] = ("bar", 16, n, {"duration": ramp})
    r = rows(spec)
    slid = {"r0f0": 0.07, "r1f0": 0.16, "r2f0": 0.35, "r0f1": 0.15, "r1f1": 0.29, "r2f1": 0.42}
    for c, v in slid.items():
        r[c]["contraction"] = v
        r[c]["contraction_bottom"] = 0.03 if c.startswith("r0") else 0.08
    order = ["r0f0", "r0f1", "r1f0", "r1f1", "r2f0", "r2f1"]
    v = validate.check("sliding-h16-dx2", r, order)
    assert v["passed"] is True, v
    assert "[0.07, 0.16, 0.35]; [0.15, 0.29, 0.42]" in v["what"] and "[5.00, 2.50, 2.00]" in v["what"], v
    assert "the bottom layer's [0.03, 0.03, 0.08, 0.08, 0.08, 0.08]" in v["what"], v
    # a bottom layer that shortens more than half as much as the top fails it
    r["r1f0"]["contraction_bottom"] = 0.081
    assert validate.check("sliding-h16-dx2", r, order)["passed"] is False
    r["r1f0"]["contraction_bottom"] = 0.08
    # the second field sliding less at 1.2 than at 0.6 s fails it
    r["r2f1"]["contraction"] = 0.28
    assert validate.check("sliding-h16-dx2", r, order)["passed"] is False
    r["r2f1"]["contraction"] = 0.42
    # so does a count that grows with the ramp
    r["r2f0"]["transverse_cracks"] = r["r2f1"]["transverse_cracks"] = 4
    assert validate.check("sliding-h16-dx2", r, order)["passed"] is False
    # and a row without the measure (a case from earlier results)
    r["r2f0"]["transverse_cracks"] = r["r2f1"]["transverse_cracks"] = 2
    r["r0f0"]["contraction"] = None
    assert validate.check("sliding-h16-dx2", r, order)["passed"] is False


def test_the_hold_trend_asks_the_held_bar_to_slide_at_least_twice_as_far_with_the_same_cracks():
    assert validate.trends(False)["sliding-h16-hold"] == ["bar-h16", "bar-h16-hold0.9"]
    assert validate.cases(False)["bar-h16-hold0.9"] == (
        "bar",
        {"thickness": 16, "hold": 0.9, "duration": 0.3},
    )
    r = rows({"ramp": ("bar", 16, 5, {"duration": 0.3}), "held": ("bar", 16, 5, {"duration": 0.3})})
    r["held"]["options"] = {"thickness": 16, "hold": 0.9}
    r["ramp"]["contraction"], r["held"]["contraction"] = 0.073, 0.176
    r["held"]["hold_contraction"] = [[0.35, 0.071], [0.6, 0.099], [0.85, 0.164], [1.0, 0.177], [1.2, 0.176]]
    v = validate.check("sliding-h16-hold", r, ["ramp", "held"])
    assert v["passed"] is True, v
    assert "held 0.9 s" in v["what"] and "[0.073] -> [0.176]" in v["what"] and "cracks 5 -> 5" in v["what"], v
    assert "[0.071, 0.099, 0.164, 0.177, 0.176], the last two frames within 0.005" in v["what"], v
    # still sliding at the end of the hold fails it
    r["held"]["hold_contraction"][-1][1] = 0.185
    assert validate.check("sliding-h16-hold", r, ["ramp", "held"])["passed"] is False
    r["held"]["hold_contraction"][-1][1] = 0.176
    # sliding less than twice as far fails it
    r["held"]["contraction"] = 0.14
    assert validate.check("sliding-h16-hold", r, ["ramp", "held"])["passed"] is False
    # so does a crack formed while it holds
    r["held"]["contraction"], r["held"]["transverse_cracks"] = 0.176, 6
    assert validate.check("sliding-h16-hold", r, ["ramp", "held"])["passed"] is False
    # and rows without the measures
    r["held"]["transverse_cracks"] = 5
    assert validate.check("sliding-h16-hold", r, ["ramp", "held"])["passed"] is True
    r["held"]["hold_contraction"] = []
    assert validate.check("sliding-h16-hold", r, ["ramp", "held"])["passed"] is False
    r["held"]["hold_contraction"], r["ramp"]["contraction"] = [[1.0, 0.177], [1.2, 0.176]], None
    assert validate.check("sliding-h16-hold", r, ["ramp", "held"])["passed"] is False


def test_the_hold_contraction_is_read_from_the_vtk_frames_after_the_ramp(tmp_path):
    import numpy as np
    import vtk
    from vtk.util.numpy_support import numpy_to_vtk

    # a bar of 2 real layers on a virtual one, its top shortened by c of its free shrinkage
    x = 0.002 * np.arange(20)
    ref = np.array([[xi, 0.0, z] for z in (-0.002, 0.0, 0.002) for xi in x])
    boundary = ref[:, 2] < -0.001
    series = []
    for k, (t, c) in enumerate(((0.2, 0.5), (0.3, 0.1), (0.6, 0.2))):
        pos = ref.copy()
        top = ref[:, 2] > 0.001
        pos[top, 0] += c * (-0.02) * (ref[top, 0] - 0.02)
        grid = vtk.vtkUnstructuredGrid()
        points = vtk.vtkPoints()
        points.SetData(numpy_to_vtk(pos, deep=True))
        grid.SetPoints(points)
        for name, values in (
            ("displacement", pos - ref),
            ("shrinkage", np.where(boundary, 0.0, -0.06)),
            ("boundary", boundary.astype(np.int32)),
        ):
            a = numpy_to_vtk(np.ascontiguousarray(values), deep=True)
            a.SetName(name)
            grid.GetPointData().AddArray(a)
        w = vtk.vtkXMLUnstructuredGridWriter()
        w.SetFileName(str(tmp_path / f"sph-{k}.vtu"))
        w.SetInputData(grid)
        w.Write()
        series.append(f'<DataSet timestep="{t}" part="0" file="sph-{k}.vtu"/>')
    (tmp_path / "sph-series.pvd").write_text(
        '<?xml version="1.0"?><VTKFile type="Collection"><Collection>'
        + "".join(series)
        + "</Collection></VTKFile>"
    )
    h = validate.hold_contraction(tmp_path, 0.3)
    assert [t for t, _ in h] == [0.3, 0.6]
    assert [c for _, c in h] == pytest.approx([0.1, 0.2], rel=1e-9)


def test_a_bar_rows_contraction_is_read_from_its_fields():
    import numpy as np

    # a bar of 2 layers on one virtual layer; the top shortens by 0.25 of its free
    # shrinkage (-0.06 / 3)
    x = 0.002 * np.arange(50)
    ref = np.array([[xi, 0.0, z] for z in (-0.002, 0.0, 0.002) for xi in x])
    boundary = ref[:, 2] < -0.001
    shrinkage = np.where(boundary, 0.0, -0.06)
    pos = ref.copy()
    top = ref[:, 2] > 0.001
    pos[top, 0] += 0.25 * (-0.02) * (ref[top, 0] - 0.03)
    fields = {"refPos": ref, "pos": pos, "shrinkage": shrinkage, "isBoundary": boundary}
    assert validate.bar_contraction(fields) == pytest.approx(0.25, rel=1e-12)
    # the bottom real layer did not shorten: the virtual layer below it does not count
    assert validate.bar_contraction(fields, layer=0) == pytest.approx(0.0, abs=1e-15)
    # no shrinkage (a drying run read before it shrank): no measure
    assert validate.bar_contraction(dict(fields, shrinkage=np.zeros(len(ref)))) is None


def test_the_base_zone_counts_the_layers_broken_from_the_bottom_and_the_bottom_layers_fractures():
    import numpy as np

    # 4 layers of 10 particles at dx = 2 mm: the bottom layer broke 3 times per particle on
    # average, the second on 6 of 10 particles, the third on 4 of 10 (above the zone)
    z = np.repeat(0.001 + 0.002 * np.arange(4), 10)
    ref = np.c_[np.zeros(40), np.zeros(40), z]
    fractures = np.zeros(40, int)
    fractures[:10] = [2, 3, 4, 3, 3, 2, 4, 3, 3, 3]
    fractures[10:16] = 1
    fractures[20:24] = 1
    dissipated = np.where(np.arange(40) < 20, 1e-6, 5e-6)  # the zone's 20 particles: 2e-5 J
    fields = {"refPos": ref, "fullFractures": fractures, "dissipated": dissipated}
    zone = validate.base_zone(fields, 0.002, footprint_area=1e-3, g_i=0.02)
    assert zone["base_zone_mm"] == pytest.approx(4.0)
    assert zone["base_zone_energy_over_GI"] == pytest.approx(2e-5 / (0.02 * 1e-3))
    assert zone["bottom_fractures_per_particle"] == pytest.approx(3.0)


def test_the_sliding_figure_is_drawn_only_when_every_case_has_its_contraction(tmp_path):
    spec = {}
    needed = []
    for ramp, name in ((0.3, "bar-h16"), (0.6, "bar-h16-ramp0.6")):
        for case, n in zip(validate.strength_fields(name), (5, 4, 5)):
            spec[case] = ("bar", 16, n, {"duration": ramp})
            needed.append(case)
    r = rows(spec)
    for k, c in enumerate(needed):
        r[c]["contraction"], r[c]["contraction_bottom"] = 0.1 * (1 + k), 0.03
    assert validate.plot_sliding(r, needed, tmp_path / "sliding.png") is True
    assert (tmp_path / "sliding.png").stat().st_size > 10_000
    r[needed[-1]]["contraction"] = None
    assert validate.plot_sliding(r, needed, tmp_path / "none.png") is False
    assert not (tmp_path / "none.png").exists()


def test_the_wall_shear_trends_run_the_16_mm_bar_and_the_thickness_trends_with_wall_shear_0_5():
    t, c = validate.trends(False), validate.cases(False)
    assert t["rate-h16-dx2-wall-shear"] == validate.strength_fields(
        "bar-h16-wallshear0.5"
    ) + validate.strength_fields("bar-h16-wallshear0.5-ramp0.6")
    assert t["rate-h16-dx2-wall-shear-slower"][3:] == validate.strength_fields("bar-h16-wallshear0.5-ramp1.2")
    assert c["bar-h16-wallshear0.5-seed3"] == (
        "bar",
        {"thickness": 16, "wall-shear": 0.5, "seed": 3, "duration": 0.3},
    )
    assert c["bar-h16-wallshear0.5-ramp1.2-seed2"] == (
        "bar",
        {"thickness": 16, "wall-shear": 0.5, "duration": 1.2, "seed": 2},
    )
    assert [c[n][1]["thickness"] for n in t["bar-thickness-wall-shear"]] == [8, 12, 16]
    assert all(
        c[n][1]["duration"] == 1.2 and c[n][1]["wall-shear"] == 0.5 for n in t["bar-thickness-wall-shear"]
    )
    assert c["disc-h16-wallshear0.5"] == ("disc", {"thickness": 16, "wall-shear": 0.5})
    # the option reaches the child's command line
    cmd = validate.command("yade", "bar", c["bar-h16-wallshear0.5"][1], Path("/tmp/x"), 1)
    assert cmd[cmd.index("--wall-shear") + 1] == "0.5"
    # and each trend's verdict is the one of its kind
    spec = {f"f{k}": ("bar", 16, n, {"spacing_mm": 30.0}) for k, n in enumerate((5, 6, 5))}
    spec.update(
        {f"s{k}": ("bar", 16, n, {"spacing_mm": 30.0, "duration": 0.6}) for k, n in enumerate((5, 5, 5))}
    )
    v = validate.check("rate-h16-dx2-wall-shear", rows(spec), ["f0", "f1", "f2", "s0", "s1", "s2"])
    assert v["passed"] is True and "(6.2 %)" in v["what"], v
    spec.update(
        {f"s{k}": ("bar", 16, n, {"spacing_mm": 30.0, "duration": 0.6}) for k, n in enumerate((4, 5, 5))}
    )
    assert (
        validate.check("rate-h16-dx2-wall-shear", rows(spec), ["f0", "f1", "f2", "s0", "s1", "s2"])["passed"]
        is False
    )  # 5.33 -> 4.67: -12.5 %
    spec = {
        "a": ("bar", 8, 7, {"spacing_mm": 26.0}),
        "b": ("bar", 12, 5, {"spacing_mm": 33.0}),
        "c": ("bar", 16, 5, {"spacing_mm": 40.0}),
    }
    assert validate.check("bar-thickness-wall-shear", rows(spec), ["a", "b", "c"])["passed"] is True
    spec["c"] = ("bar", 16, 7, {"spacing_mm": 40.0})  # no fewer cracks at 16 mm than at 8
    assert validate.check("bar-thickness-wall-shear", rows(spec), ["a", "b", "c"])["passed"] is False
