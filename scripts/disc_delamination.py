"""Why the thick disc's top does not crack: the disc parts from its base first.

    yade -n -x scripts/disc_delamination.py                 # h = 16 mm, dx = 2 mm: two runs, ~8 min
    yade -n -x scripts/disc_delamination.py --from-outputs  # only the analysis of earlier runs

Runs the disc of scripts/disc.py (the paper's loading: shrinkage from 2 % at the top to
1 % at the bottom, fixed base) twice, one after the other in this YADE session:

- ``bonded``: as scripts/disc.py runs it;
- ``strong-bottom``: the same, with the strengths of the lowest layer of real particles
  (the soil against the base) five times the soil's: an interface that cannot part.

and reads, frame by frame from their VTK output (hmsph.analysis.delamination), the mean
in-plane stress at the top's centre (within half the radius), how far the damage of the
bottom layer has spread at its rim and at its centre, the interface shear at the rim, and
the layers that fractured. Then it asserts what doc/validation.md states:

- bonded: the bottom layer takes damage over half of its rim before over half of its
  centre (the parting starts at the rim); the top's centre peaks below the tensile
  strength and relaxes to at most half of its peak at the end; the top does not crack
  (under 5 % of its particles by the crack maps' rule);
- strong-bottom: the bottom layer does not fracture (under 5 %), a layer within the three
  above it does (over 30 %): the parting moves up; the top's centre peaks higher than in
  the bonded disc but below the strength, and the top still does not crack.

Exits with 1 when a statement fails. Writes to --out (default out/disc-delamination): the
two runs' folders, ``results.json`` (the measures per frame, the statements and their
verdicts, the commit) and ``disc_delamination.png``. ``--also FOLDER ...`` reports the same
measures for other disc runs (e.g. the validation runner's dx = 1 mm discs).
"""
from __future__ import annotations

import glob
import json
import sys
from pathlib import Path

_SELF = Path(__file__) if Path(__file__).name == "disc_delamination.py" else Path(sys.argv[0])
ROOT = _SELF.resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))

import numpy as np  # noqa: E402

from hmsph.analysis import delamination  # noqa: E402
from hmsph.framework import outputs  # noqa: E402
from hmsph.framework import summary as run_summary  # noqa: E402

CASES = ("bonded", "strong-bottom")
BOTTOM_STRENGTH_FACTOR = 5.0


def argument_parser():
    p = outputs.study_parser(
        "disc_delamination.py", __doc__.split("\n")[0], "out/disc-delamination", "disc", threads=1
    )
    p.add_argument("--frames", type=int, default=10, help="VTK frames per run (default %(default)d)")
    p.add_argument(
        "--also",
        nargs="*",
        default=[],
        metavar="FOLDER",
        help="output folders of other disc runs (scripts/disc.py) to analyse and report " "(not assert)",
    )
    return p


def run_case(case: str, args, folder: Path):
    from hmsph import runs

    opts = dict(
        thickness=args.thickness / 1000,
        spacing=args.spacing / 1000,
        threads=args.threads,
        vtk_frames=args.frames,
        out=str(folder),
    )
    setup = runs.prepare("disc", opts)
    if case == "strong-bottom":
        z = setup.sample.real_positions[:, 2]
        lowest = z < z.min() + 0.5 * setup.sample.spacing
        strength = np.ones(len(z)) if setup.strength is None else setup.strength.copy()
        strength[lowest] *= BOTTOM_STRENGTH_FACTOR
        setup.strength = strength
        print(
            f"{case}: the strengths of the {int(lowest.sum())} particles of the lowest layer "
            f"x {BOTTOM_STRENGTH_FACTOR:g}"
        )
    runs.start(runs.build(setup))


def read_frame(path: str) -> dict:
    f = outputs.read_vtk_frame(path, ("stress", "maxDamage", "fullFractures", "shrinkage"))
    real = ~f["isBoundary"]
    return {
        "ref": f["refPos"][real],
        "stress": f["stress"].reshape(-1, 3, 3)[real],
        "maxDamage": f["maxDamage"][real],
        "fullFractures": f["fullFractures"][real],
        "shrinkage": f["shrinkage"][real],
    }


def analyse(folder: Path) -> dict:
    summary = json.loads((folder / "summary.json").read_text())
    sig_t = summary["parameters"]["material"]["tensile_strength"]
    threshold = summary["parameters"]["crack_threshold"]
    frames = []
    for path in sorted(glob.glob(str(folder / "sph-*.vtu"))):
        f = read_frame(path)
        m = delamination.frame_measures(
            f["ref"], f["stress"], f["maxDamage"], f["fullFractures"], sig_t, threshold
        )
        top = f["ref"][:, 2] >= f["ref"][:, 2].max() - 1e-6
        m["shrinkage"] = float(f["shrinkage"][top].mean())
        m["file"] = Path(path).name
        frames.append(m)
    return {"frames": frames, "history": delamination.history(frames), "tensile_strength": sig_t}


def statements(res: dict) -> list:
    """(statement, passed, measured) for each claim of the module docstring."""
    b, s = res["bonded"]["history"], res["strong-bottom"]["history"]
    sb = s["final_layer_fully_fractured"]
    return [
        (
            "bonded: the bottom layer's rim is damaged before its centre",
            b["rim_first"],
            f"over half of the rim at frame {b['rim_frame']}, of the centre at frame {b['centre_frame']}",
        ),
        (
            "bonded: the top's centre peaks below the tensile strength",
            b["peak_top_centre_stress"] < 1,
            f"peak {b['peak_top_centre_stress']:.2f} sig_t at a top shrinkage of "
            f"{100 * b['shrinkage_at_peak']:.2f} %",
        ),
        (
            "bonded: the top's centre relaxes to at most half its peak",
            b["final_top_centre_stress"] <= 0.5 * b["peak_top_centre_stress"],
            f"{b['final_top_centre_stress']:.2f} sig_t at the end",
        ),
        (
            "bonded: the top does not crack",
            b["final_top_cracked"] < 0.05,
            f"{100 * b['final_top_cracked']:.1f} % of the top cracked",
        ),
        (
            "strong-bottom: the bottom layer does not fracture, one of the three above does",
            sb[0] < 0.05 and max(sb[1:4]) > 0.3,
            "fully fractured per layer from the bottom: " + ", ".join(f"{x:.2f}" for x in sb),
        ),
        (
            "strong-bottom: the top's centre peaks higher than bonded, below the strength",
            b["peak_top_centre_stress"] < s["peak_top_centre_stress"] < 1,
            f"peak {s['peak_top_centre_stress']:.2f} sig_t at {100 * s['shrinkage_at_peak']:.2f} %",
        ),
        (
            "strong-bottom: the top does not crack",
            s["final_top_cracked"] < 0.05,
            f"{100 * s['final_top_cracked']:.1f} % of the top cracked",
        ),
    ]


def plot(res: dict, path: Path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for case, style in zip(CASES, ("-", "--")):
        fr = res[case]["frames"]
        shr = [-100 * f["shrinkage"] for f in fr]
        ax[0].plot(shr, [f["top_centre_stress"] for f in fr], "k" + style, label=f"{case}: top, centre")
        ax[0].plot(shr, [f["bottom_centre_stress"] for f in fr], "b" + style, label=f"{case}: bottom, centre")
        rim, centre = [f["bottom_damaged_rim"] for f in fr], [f["bottom_damaged_centre"] for f in fr]
        ax[1].plot(shr, rim, "r" + style, label=f"{case}: bottom rim (r > 0.8 R)")
        ax[1].plot(shr, centre, "g" + style, label=f"{case}: bottom centre (r < 0.4 R)")
    ax[0].axhline(1, color="grey", lw=0.8)
    ax[0].set(
        xlabel="shrinkage of the top layer [%]",
        ylabel="in-plane stress / tensile strength",
        title="mean in-plane stress within R / 2",
    )
    ax[1].set(
        xlabel="shrinkage of the top layer [%]", ylabel="fraction damaged", title="damage of the bottom layer"
    )
    for a in ax:
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    parser = argument_parser()
    args = parser.parse_args(argv)
    for name in ("thickness", "spacing", "threads", "frames"):
        if not getattr(args, name) > 0:
            parser.error(f"--{name} must be positive, got {getattr(args, name)}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    res = outputs.study_runs(
        "disc_delamination", CASES, out, args.from_outputs, lambda c, f: run_case(c, args, f), analyse
    )
    if res is None:
        return 2
    others = {Path(folder).name: analyse(Path(folder))["history"] for folder in args.also}
    for folder, h in others.items():
        print(f"{folder}: " + ", ".join(f"{k} {v}" for k, v in h.items()))
    verdicts = statements(res)
    records, passed = run_summary.statements(verdicts)
    doc = {
        "commit": run_summary.commit(ROOT),
        "thickness_mm": args.thickness,
        "spacing_mm": args.spacing,
        "bottom_strength_factor": BOTTOM_STRENGTH_FACTOR,
        "cases": res,
        "others": others,
        "statements": records,
    }
    (out / "results.json").write_text(json.dumps(doc, indent=1))
    plot(res, out / "disc_delamination.png")
    print(f"disc_delamination: {out / 'results.json'}, {out / 'disc_delamination.png'}")
    return 0 if passed else 1


if __name__ == "__main__":
    code = main(sys.argv[1:])
    if code:
        sys.exit(code)
