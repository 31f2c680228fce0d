"""How the thick bar slides on its base: three rules for the base's pairs, and no viscosity.

    yade -n -x scripts/bar_base.py                 # h = 16 mm, dx = 2 mm, 0.3 s: four runs, ~20 min
    yade -n -x scripts/bar_base.py --from-outputs  # only the analysis of earlier runs

Runs the bar of scripts/werribee.py (h = 16 mm, dx = 2 mm, the 0.3 s ramp, strength field
1) four times, one after the other in this YADE session:

- ``across``: as scripts/werribee.py runs it (SphStressEngine.wallCuts 'across': a full
  fracture next to the base cuts the particle's pairs with the virtual particles beyond its
  crack plane, as with real ones);
- ``no-viscosity``: the same without artificial viscosity (FracturingSphMat.viscosityAlpha 0);
- ``parting``: the base as one rigid body (wallCuts 'parting': only a crack with every
  virtual neighbour beyond its plane cuts pairs with the base);
- ``never``: a fully bonded base (wallCuts 'never').

and reads from each run's fields.npz how far each layer of particles shortened as a whole
over its free shrinkage (hmsph.analysis.delamination.contraction: 0 held by the base, 1
free) and how many full fractures its particles took, and from the final scene how many of
the bottom layer's pairs with the base are left. Then it asserts what doc/validation.md
states:

- neither rule for the base's pairs keeps the bar from sliding: the top shortens at least
  as much with 'parting' and with 'never' as with 'across';
- 'never': no pair with the base is cut, the bottom layer breaks at least five times as
  often per particle as with 'across', and at least half of the top's shortening happens
  between the two lowest layers: the bar slides on its second layer instead;
- 'parting': the bottom layer breaks at least twice as often per particle as with
  'across', and a larger share of it ends with no pair to the base;
- without artificial viscosity the top shortens more than with it, by less than the 0.6 s
  ramp's bar does (the validation runner's case bar-h16-ramp0.6, from --previous): the
  viscosity is a part of the rate effect, not all of it.

Exits with 1 when a statement fails. Writes to --out (default out/bar-base): the four runs'
folders (each with ``base.json``, the base's pairs at the end), ``results.json`` (the
measures, the statements and their verdicts, the commit) and ``bar_base.png``.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

_SELF = Path(__file__) if Path(__file__).name == "bar_base.py" else Path(sys.argv[0])
ROOT = _SELF.resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))

import numpy as np  # noqa: E402

from hmsph.analysis import delamination  # noqa: E402
from hmsph.framework import checks, outputs  # noqa: E402
from hmsph.framework import summary as run_summary  # noqa: E402

# case: (SphStressEngine.wallCuts, FracturingSphMat.viscosityAlpha or None for the default)
CASES = {
    "across": ("across", None),
    "no-viscosity": ("across", 0.0),
    "parting": ("parting", None),
    "never": ("never", None),
}
PREVIOUS = ROOT / "doc" / "data" / "validate-2026-12-25-h16-ramp2.4.json"
SLOWER_CASE = "bar-h16-ramp0.6"  # the validation runner's 16 mm bar at twice the ramp


def argument_parser():
    p = outputs.study_parser("bar_base.py", __doc__.split("\n")[0], "out/bar-base", "bar", threads=2)
    p.add_argument("--duration", type=float, default=0.3, help="ramp time [s] (default %(default)g)")
    p.add_argument(
        "--previous",
        default=str(PREVIOUS),
        help=f"the validation runner's results.json holding {SLOWER_CASE} (default %(default)s)",
    )
    return p


def run_case(case: str, args, folder: Path):
    from hmsph import runs
    from yade import O

    wall_cuts, alpha = CASES[case]
    opts = dict(
        thickness=args.thickness / 1000,
        spacing=args.spacing / 1000,
        duration=args.duration,
        threads=args.threads,
        vtk_frames=0,
        out=str(folder),
    )
    r = runs.build(runs.prepare("bar", opts))
    engine = next(e for e in O.engines if type(e).__name__ == "SphStressEngine")
    engine.wallCuts = wall_cuts
    if alpha is not None:
        for mat in {id(b.material): b.material for b in O.bodies}.values():
            mat.viscosityAlpha = alpha
    alpha_now = O.bodies[0].material.viscosityAlpha
    print(f"{case}: SphStressEngine.wallCuts {wall_cuts!r}, viscosityAlpha {alpha_now:g}")
    runs.start(r)
    (folder / "base.json").write_text(json.dumps(dict(base_pairs(O), wallCuts=wall_cuts), indent=1))


def base_pairs(O) -> dict:
    """The pairs of the bottom layer's particles with the base at the end of a run: left
    (real interactions with a virtual particle) and cut (virtual ids in their severed lists)."""
    virtual = {b.id for b in O.bodies if b.state.isBoundary}
    real = [b for b in O.bodies if b.id not in virtual]
    z = np.array([b.state.refPos[2] for b in real])
    bottom = [b for b, zz in zip(real, z) if zz < z.min() + 1e-9]
    left = np.array(
        [
            sum(1 for i in O.interactions.withBody(b.id) if i.isReal and i.id1 + i.id2 - b.id in virtual)
            for b in bottom
        ]
    )
    cut = np.array([sum(1 for q in b.state.severed if q in virtual) for b in bottom])
    return {
        "bottom_particles": len(bottom),
        "base_pairs_left_mean": float(left.mean()),
        "base_pairs_cut_mean": float(cut.mean()),
        "no_base_pair_fraction": float((left == 0).mean()),
        "real_with_base_pairs_cut": int(sum(1 for b in real if set(b.state.severed) & virtual)),
    }


def analyse(folder: Path) -> dict:
    summary = json.loads((folder / "summary.json").read_text())
    f = dict(np.load(folder / "fields.npz"))
    real = ~np.asarray(f["isBoundary"], bool)
    fractures = np.asarray(f["fullFractures"])[real]
    heights, index = delamination.layers(np.asarray(f["refPos"])[real, 2])
    layers = [
        {
            "z_mm": float(1e3 * h),
            "contraction": float(delamination.fields_contraction(f, layer=k)),
            "fractures_per_particle": float(fractures[index == k].mean()),
        }
        for k, h in enumerate(heights)
    ]
    m = summary["measures"]
    return {
        "transverse_cracks": m.get("n_transverse_cracks"),
        "time_steps": summary["time_steps"],
        "wall_time_s": summary["wall_time_s"],
        "viscosity_alpha": summary["parameters"]["sph_material"]["viscosityAlpha"],
        "layers": layers,
        "top_contraction": layers[-1]["contraction"],
        "base": json.loads((folder / "base.json").read_text()),
    }


def previous_contraction(path: str, case: str) -> float | None:
    try:
        rows = json.loads(Path(path).read_text())["rows"]
    except (OSError, KeyError, ValueError):
        return None
    return next((r.get("contraction") for r in rows if r["case"] == case), None)


def statements(res: dict, slower: float | None) -> list:
    """(statement, passed, measured) for each claim of the module docstring."""
    a, nv, p, nb = (res[c] for c in CASES)
    top = {c: res[c]["top_contraction"] for c in CASES}
    ff0 = {c: res[c]["layers"][0]["fractures_per_particle"] for c in CASES}
    layer_step = nb["layers"][1]["contraction"] - nb["layers"][0]["contraction"]
    out = [
        (
            "neither rule for the base's pairs keeps the bar from sliding",
            top["parting"] >= top["across"] and top["never"] >= top["across"],
            "top contraction: across {across:.3f}, parting {parting:.3f}, never {never:.3f}".format(**top),
        ),
        (
            "never: no pair with the base cut, the bottom layer breaks >= 5x as often, the slip is above it",
            nb["base"]["real_with_base_pairs_cut"] == 0
            and ff0["never"] >= 5 * ff0["across"]
            and layer_step >= 0.5 * top["never"],
            f"{nb['base']['real_with_base_pairs_cut']} particles with a pair to the base cut; bottom layer "
            f"{ff0['never']:.2f} full fractures per particle against {ff0['across']:.2f}; contraction of the "
            f"two lowest layers {nb['layers'][0]['contraction']:.3f} and "
            f"{nb['layers'][1]['contraction']:.3f} (top {top['never']:.3f})",
        ),
        (
            "parting: the bottom layer breaks >= 2x as often, more of it ends with no pair to the base",
            ff0["parting"] >= 2 * ff0["across"]
            and p["base"]["no_base_pair_fraction"] > a["base"]["no_base_pair_fraction"],
            f"bottom layer {ff0['parting']:.2f} full fractures per particle against {ff0['across']:.2f}; "
            f"with no pair to the base {p['base']['no_base_pair_fraction']:.2f} against "
            f"{a['base']['no_base_pair_fraction']:.2f}",
        ),
    ]
    if slower is None:
        out.append((f"no viscosity: no {SLOWER_CASE} row in --previous to compare with", False, "-"))
    else:
        share = (top["no-viscosity"] - top["across"]) / (slower - top["across"])
        out.append(
            (
                "no viscosity: the top slides more, by less than at twice the ramp",
                top["across"] < top["no-viscosity"] < slower,
                f"top contraction {top['no-viscosity']:.3f} against {top['across']:.3f} with viscosity and "
                f"{slower:.3f} at twice the ramp ({SLOWER_CASE}): {100 * share:.0f} % of that change",
            )
        )
    return out


def plot(res: dict, path: Path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for case, style in zip(CASES, ("ko-", "bs--", "g^-", "rv-")):
        layers = res[case]["layers"]
        z = [x["z_mm"] for x in layers]
        ax[0].plot([x["contraction"] for x in layers], z, style, label=case)
        ax[1].semilogx([max(x["fractures_per_particle"], 1e-2) for x in layers], z, style, label=case)
    ax[0].set(
        xlabel="shortening of the layer / its free shrinkage",
        ylabel="height of the layer [mm]",
        title="how far each layer slid",
    )
    ax[1].set(
        xlabel="full fractures per particle", ylabel="height of the layer [mm]", title="how often it broke"
    )
    ax[0].legend(fontsize=8), ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    parser = argument_parser()
    args = parser.parse_args(argv)
    try:
        for name in ("thickness", "spacing", "duration", "threads"):
            checks.positive(f"--{name}", getattr(args, name))
    except ValueError as e:
        parser.error(str(e))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if not args.from_outputs:
        from hmsph.framework import threads

        threads.ensure(threads.requested(args.threads, default=2))
    res = outputs.study_runs(
        "bar_base", CASES, out, args.from_outputs, lambda c, f: run_case(c, args, f), analyse, "base.json"
    )
    if res is None:
        return 2
    for case in CASES:
        layers = res[case]["layers"]
        print(
            f"{case}: {res[case]['transverse_cracks']} transverse cracks; contraction per layer "
            + ", ".join(f"{x['contraction']:.3f}" for x in layers)
            + "; full fractures per particle "
            + ", ".join(f"{x['fractures_per_particle']:.2f}" for x in layers)
            + f"; base pairs left {res[case]['base']['base_pairs_left_mean']:.1f}, cut "
            f"{res[case]['base']['base_pairs_cut_mean']:.1f} per bottom particle"
        )
    slower = previous_contraction(args.previous, SLOWER_CASE)
    verdicts = statements(res, slower)
    records, passed = run_summary.statements(verdicts)
    results = dict(
        commit=run_summary.commit(ROOT),
        thickness_mm=args.thickness,
        spacing_mm=args.spacing,
        duration_s=args.duration,
        slower_case_contraction=slower,
        cases=res,
        statements=records,
    )
    (out / "results.json").write_text(json.dumps(results, indent=1))
    plot(res, out / "bar_base.png")
    print(f"bar_base: {out / 'results.json'}, {out / 'bar_base.png'}")
    return int(not passed)


exit_code = main(sys.argv[1:]) if __name__ == "__main__" else 0
if exit_code:
    sys.exit(exit_code)
