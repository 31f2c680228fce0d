"""scripts/bar_base.py without running YADE: each statement's verdict on measures that
satisfy it and on measures that break it, and the layers read from a bar's fields."""
import copy
import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("bar_base", ROOT / "scripts" / "bar_base.py")
bar_base = importlib.util.module_from_spec(spec)
spec.loader.exec_module(bar_base)


def case(contractions, fractures, cut=10, none=0.2):
    return {
        "layers": [
            {"z_mm": 1 + 2 * k, "contraction": c, "fractures_per_particle": f}
            for k, (c, f) in enumerate(zip(contractions, fractures))
        ],
        "top_contraction": contractions[-1],
        "base": {"real_with_base_pairs_cut": cut, "no_base_pair_fraction": none},
    }


# measures shaped like the 16 mm bar's at the 0.3 s ramp
GOOD = {
    "across": case([0.03, 0.045, 0.07], [2.5, 0.4, 0.1], none=0.24),
    "no-viscosity": case([0.03, 0.05, 0.09], [2.3, 0.4, 0.1]),
    "parting": case([0.05, 0.08, 0.14], [9.7, 1.6, 0.1], none=0.48),
    "never": case([0.008, 0.081, 0.127], [22.4, 3.3, 0.1], cut=0),
}


def verdicts(res, slower=0.158):
    return [ok for _, ok, _ in bar_base.statements(res, slower)]


def test_every_statement_passes_on_measures_that_satisfy_it():
    assert verdicts(GOOD) == [True, True, True, True]


@pytest.mark.parametrize(
    "change, failed",
    [
        # a rule that keeps the top from sliding as far as the default does
        (lambda r: r["parting"].update(top_contraction=0.05), 0),
        # a bonded base that lost a pair, or whose slip is not between its two lowest layers
        (lambda r: r["never"]["base"].update(real_with_base_pairs_cut=1), 1),
        (lambda r: r["never"]["layers"][1].update(contraction=0.05), 1),
        (lambda r: r["never"]["layers"][0].update(fractures_per_particle=10.0), 1),
        # a parting rule whose bottom layer breaks no more often, or parts less
        (lambda r: r["parting"]["layers"][0].update(fractures_per_particle=4.0), 2),
        (lambda r: r["parting"]["base"].update(no_base_pair_fraction=0.2), 2),
        # no viscosity sliding less, or more than twice the ramp
        (lambda r: r["no-viscosity"].update(top_contraction=0.06), 3),
        (lambda r: r["no-viscosity"].update(top_contraction=0.2), 3),
    ],
)
def test_each_statement_fails_when_its_measure_breaks_it(change, failed):
    res = copy.deepcopy(GOOD)
    change(res)
    v = verdicts(res)
    assert not v[failed] and sum(v) == 3


def test_the_viscosity_statement_fails_without_the_slower_ramps_row(tmp_path):
    assert verdicts(GOOD, slower=None)[3] is False
    rows = {
        "rows": [{"case": "bar-h16-ramp0.6", "contraction": 0.158}, {"case": "bar-h16", "contraction": 0.07}]
    }
    (tmp_path / "r.json").write_text(json.dumps(rows))
    assert bar_base.previous_contraction(str(tmp_path / "r.json"), "bar-h16-ramp0.6") == 0.158
    assert bar_base.previous_contraction(str(tmp_path / "missing.json"), "bar-h16-ramp0.6") is None


def test_layers_read_from_fields_give_each_layers_contraction_and_fractures(tmp_path):
    # two layers of a 10 mm bar, the bottom held, the top contracted by half its free shrinkage
    x = np.linspace(0, 0.01, 6)
    ref = np.array([(xi, 0.0, z) for z in (0.001, 0.003) for xi in x])
    free = 0.05 / 3  # linear free shrinkage of a volumetric -0.05
    pos = ref.copy()
    top = ref[:, 2] > 0.002
    pos[top, 0] = ref[top, 0] * (1 - 0.5 * free)
    fields = {
        "refPos": ref,
        "pos": pos,
        "shrinkage": np.full(len(ref), -0.05),
        "fullFractures": np.where(top, 0, 3),
        "isBoundary": np.zeros(len(ref), bool),
    }
    np.savez(tmp_path / "fields.npz", **fields)
    (tmp_path / "summary.json").write_text(
        json.dumps(
            {
                "measures": {"n_transverse_cracks": 2},
                "time_steps": 10,
                "wall_time_s": 1.0,
                "parameters": {"sph_material": {"viscosityAlpha": 1.0}},
            }
        )
    )
    (tmp_path / "base.json").write_text(json.dumps({"no_base_pair_fraction": 0.5}))
    res = bar_base.analyse(tmp_path)
    assert [la["fractures_per_particle"] for la in res["layers"]] == [3.0, 0.0]
    assert res["layers"][0]["contraction"] == pytest.approx(0.0, abs=1e-12)
    assert res["top_contraction"] == pytest.approx(0.5, rel=1e-9)
    assert res["transverse_cracks"] == 2 and res["base"]["no_base_pair_fraction"] == 0.5
