#!/usr/bin/env python3
"""Thickness and spacing studies of the desiccation runs.

Runs scripts/werribee.py and scripts/disc.py one after the other, each in its own YADE
process, then plots crack count and crack spacing against thickness:

    python3 scripts/thickness_study.py --yade build/yade-hmsph            # all cases
    python3 scripts/thickness_study.py --cases bar-h8 bar-h12 --dry-run   # show the commands

Cases (--cases; default: the thickness study): bar-h8, bar-h12, bar-h16, disc-h4,
disc-h8, disc-h16 at --spacing (default 2 mm), and the spacing study bar-h16-dx1.4,
bar-h16-dx1.0, bar-h16-dx0.8 (run only when named). A case whose summary.json exists in
its folder is not run again (--redo runs it again). --include adds the rows of earlier
studies (their results.json) to the table and the figures, so that runs made on other
days or machines are plotted together; a case run or read now replaces an included row
of the same name. Outputs: <out>/<case>/ (the scripts' outputs), <out>/results.json (one
row per case, included ones too), <out>/thickness_study.png, <out>/spacing_study.png when
bars of one thickness ran at two spacings or more, and a Markdown table on stdout.
"""
from __future__ import annotations

import argparse
import json
import shlex
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))

from hmsph.framework import child  # noqa: E402
from hmsph.framework import summary as run_summary  # noqa: E402
from hmsph.framework.progress import say  # noqa: E402

THICKNESS_CASES = ["bar-h8", "bar-h12", "bar-h16", "disc-h4", "disc-h8", "disc-h16"]
SPACING_CASES = ["bar-h16-dx1.4", "bar-h16-dx1.0", "bar-h16-dx0.8"]


def parse_case(name: str, spacing_mm: float):
    """'bar-h12' -> ('bar', 12.0, spacing); 'bar-h16-dx1.4' -> ('bar', 16.0, 1.4)."""
    parts = name.split("-")
    if len(parts) not in (2, 3) or parts[0] not in ("bar", "disc") or not parts[1].startswith("h"):
        raise ValueError(f"case must look like bar-h8, disc-h4 or bar-h16-dx1.4, got {name!r}")
    try:
        h = float(parts[1][1:])
        dx = float(parts[2][2:]) if len(parts) == 3 else spacing_mm
    except ValueError:
        raise ValueError(f"case {name!r}: thickness and spacing must be numbers (mm)") from None
    if len(parts) == 3 and not parts[2].startswith("dx"):
        raise ValueError(f"case {name!r}: the third part must be dx<spacing in mm>")
    return parts[0], h, dx


def command(yade, kind, h, dx, out, threads, extra):
    """The child run of one case: ``<yade> -n -x scripts/werribee.py|disc.py <options>``
    (``yade``: a list, or a string split like a shell)."""
    script = ROOT / "scripts" / ("werribee.py" if kind == "bar" else "disc.py")
    return child.script_command(
        yade,
        script,
        [
            "--thickness",
            f"{h:g}",
            "--spacing",
            f"{dx:g}",
            "--out",
            str(out),
            "--threads",
            str(threads),
            "--progress-period",
            "60",
        ]
        + list(extra),
    )


def row(case, kind, h, dx, summ):
    m = summ["measures"]
    length = m["total_crack_length_m"]
    return {
        "case": case,
        "kind": kind,
        "thickness_mm": h,
        "spacing_mm": dx,
        "particles": summ["particles"],
        "fixed_particles": summ["fixed_particles"],
        "time_steps": summ["time_steps"],
        "wall_time_s": summ["wall_time_s"],
        "peak_memory_mb": summ["peak_memory_mb"],
        "threads": summ["parameters"].get("threads"),
        "first_crack_shrinkage": summ["first_crack_shrinkage"],
        "full_fractures": summ["full_fractures"],
        "transverse_cracks": m["n_transverse_cracks"],
        "transverse_spacing_mm": None
        if m["transverse_spacing_mean_m"] is None
        else 1e3 * m["transverse_spacing_mean_m"],
        "segments": m["n_segments"],
        "junctions": m["n_junctions"],
        "clods": m["n_clods"],
        "cif": m["crack_intensity_factor"],
        "crack_length_mm": 1e3 * length,
        # area / crack length: the spacing of parallel cracks, a mean clod size otherwise
        "area_per_length_mm": 1e3 * m["total_area_m2"] / length if length > 0 else None,
        "depth_mean_mm": 1e3 * m["crack_depth_mean_m"],
    }


def plot(rows, path):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 4), layout="constrained")
    a, b = fig.subplots(1, 2)
    for kind, marker in (("bar", "o"), ("disc", "s")):
        rs = sorted(
            (r for r in rows if r["kind"] == kind and r["spacing_mm"] == rows_spacing(rows, kind)),
            key=lambda r: r["thickness_mm"],
        )
        if not rs:
            continue
        h = [r["thickness_mm"] for r in rs]
        if kind == "bar":
            a.plot(h, [r["transverse_cracks"] for r in rs], marker + "-", label="bar: transverse cracks")
            b.plot(
                h,
                [r["transverse_spacing_mm"] for r in rs],
                marker + "-",
                label="bar: mean transverse spacing",
            )
        else:
            a.plot(h, [r["segments"] for r in rs], marker + "--", label="disc: crack segments")
            a.plot(h, [r["clods"] for r in rs], marker + ":", label="disc: clods")
        b.plot(h, [r["area_per_length_mm"] for r in rs], marker + "--", label=f"{kind}: area / crack length")
    save_count_and_spacing(
        fig, a, b, "thickness [mm]", "SPH desiccation: crack count and spacing against thickness", path
    )


def save_count_and_spacing(fig, count, spacing, xlabel, title, path):
    """Labels the two panels (crack count, crack spacing) and writes the figure."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    for ax, ylabel, name in ((count, "count", "crack count"), (spacing, "spacing [mm]", "crack spacing")):
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(name)
        ax.legend(fontsize=8)
    fig.suptitle(title)
    FigureCanvasAgg(fig)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)


def spacing_series(rows):
    """The bars of one thickness run at two or more spacings, finest last: the spacing study.
    Returns (thickness, rows) for the thickness with the most spacings, or (None, [])."""
    by_h = {}
    for r in rows:
        if r["kind"] == "bar":
            by_h.setdefault(r["thickness_mm"], {})[r["spacing_mm"]] = r
    best = max(by_h.items(), key=lambda kv: (len(kv[1]), kv[0]), default=(None, {}))
    if len(best[1]) < 2:
        return None, []
    return best[0], [best[1][dx] for dx in sorted(best[1], reverse=True)]


def plot_spacing(rows, path):
    """Crack count and spacing of the bars of one thickness against the particle spacing.
    False (and no file) when the rows hold no spacing study."""
    h, rs = spacing_series(rows)
    if not rs:
        return False
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 4), layout="constrained")
    a, b = fig.subplots(1, 2)
    dx = [r["spacing_mm"] for r in rs]
    a.plot(dx, [r["transverse_cracks"] for r in rs], "o-", label="transverse cracks")
    a.plot(dx, [r["segments"] for r in rs], "s--", label="crack segments")
    b.plot(dx, [r["transverse_spacing_mm"] for r in rs], "o-", label="mean transverse spacing")
    b.plot(dx, [r["area_per_length_mm"] for r in rs], "s--", label="area / crack length")
    for ax in (a, b):
        ax.set_ylim(bottom=0)
        ax.invert_xaxis()  # finer to the right
    save_count_and_spacing(
        fig,
        a,
        b,
        "particle spacing dx [mm]",
        f"SPH desiccation, bar h = {h:g} mm: crack measures against resolution",
        path,
    )
    return True


def rows_spacing(rows, kind):
    """The spacing of the thickness study (the most common one of the kind)."""
    sp = [r["spacing_mm"] for r in rows if r["kind"] == kind]
    return max(set(sp), key=sp.count) if sp else None


def table(rows) -> str:
    cols = [
        ("case", "case"),
        ("particles", "particles"),
        ("fixed_particles", "fixed"),
        ("time_steps", "steps"),
        ("wall_time_s", "wall [s]"),
        ("first_crack_shrinkage", "first crack"),
        ("full_fractures", "fully fractured"),
        ("transverse_cracks", "transverse cracks"),
        ("transverse_spacing_mm", "spacing [mm]"),
        ("segments", "segments"),
        ("clods", "clods"),
        ("cif", "CIF"),
        ("crack_length_mm", "length [mm]"),
        ("area_per_length_mm", "area/length [mm]"),
        ("depth_mean_mm", "mean depth [mm]"),
    ]

    def fmt(v, key):
        if v is None:
            return "-"
        if key == "first_crack_shrinkage":
            return f"{100 * v:.2f} %"
        if isinstance(v, float):
            return f"{v:.3f}" if key == "cif" else f"{v:.1f}" if abs(v) < 1000 else f"{v:.0f}"
        return f"{v:,}" if isinstance(v, int) else str(v)

    lines = ["| " + " | ".join(c[1] for c in cols) + " |", "|" + "---|" * len(cols)]
    for r in rows:
        lines.append("| " + " | ".join(fmt(r[k], k) for k, _ in cols) + " |")
    return "\n".join(lines)


# what table() and the figures read of a row
REQUIRED_KEYS = (
    "case",
    "kind",
    "thickness_mm",
    "spacing_mm",
    "particles",
    "fixed_particles",
    "time_steps",
    "wall_time_s",
    "first_crack_shrinkage",
    "full_fractures",
    "transverse_cracks",
    "transverse_spacing_mm",
    "segments",
    "clods",
    "cif",
    "crack_length_mm",
    "area_per_length_mm",
    "depth_mean_mm",
)


def included_rows(paths):
    """The rows of earlier studies' results.json files, in order; a later file's row replaces an
    earlier one of the same case. ValueError naming the file when one is not a list of rows."""
    rows = {}
    for path in paths:
        try:
            data = json.loads(Path(path).read_text())
        except (OSError, ValueError) as e:
            raise ValueError(f"--include {path}: cannot read a results.json ({e})") from None
        if not isinstance(data, list) or not all(isinstance(r, dict) and "case" in r for r in data):
            raise ValueError(f"--include {path}: not a results.json (a list of rows with a 'case')")
        for r in data:
            missing = [k for k in REQUIRED_KEYS if k not in r]
            if missing:
                raise ValueError(f"--include {path}: row {r['case']!r} lacks {', '.join(missing)}")
            rows[r["case"]] = r
    return list(rows.values())


def argument_parser():
    """The study's options (unknown ones go to every run)."""
    p = argparse.ArgumentParser(prog="scripts/thickness_study.py", description=__doc__.split("\n\n")[0])
    p.add_argument(
        "--cases",
        nargs="+",
        default=THICKNESS_CASES,
        help=f"cases to run (default: {' '.join(THICKNESS_CASES)}; spacing study: {' '.join(SPACING_CASES)})",
    )
    p.add_argument(
        "--spacing", type=float, default=2.0, help="particle spacing of the thickness study [mm] (default 2)"
    )
    p.add_argument(
        "--yade",
        default=None,
        help="YADE command (default $HMSPH_YADE, else the build tree's yade-hmsph, else Debian's yade)",
    )
    p.add_argument("--threads", type=int, default=2, help="threads of each run (default 2)")
    p.add_argument("--out", default="out/study", help="output folder (default out/study)")
    p.add_argument("--redo", action="store_true", help="run cases whose summary.json exists again")
    p.add_argument("--dry-run", action="store_true", help="print the commands only")
    p.add_argument("--figure", default=None, help="figure path (default <out>/thickness_study.png)")
    p.add_argument(
        "--include",
        nargs="+",
        default=[],
        metavar="RESULTS_JSON",
        help="results.json of earlier studies whose rows are tabulated and plotted with these cases",
    )
    return p


def run_cases(cases, a, extra):
    """Run (or, with --dry-run, print) each case whose summary.json is missing (every
    case with --redo), one child YADE after the other. Returns (the rows of the cases
    that have a summary, the cases that failed)."""
    rows, failed = [], []
    yade = child.yade_command(a.yade)
    for case, kind, h, dx in cases:
        folder = Path(a.out) / case
        cmd = command(yade, kind, h, dx, folder, a.threads, extra)
        if a.dry_run:
            print(" ".join(shlex.quote(c) for c in cmd))
            continue
        if a.redo or not (folder / "summary.json").is_file():
            say(f"== {case}: {' '.join(shlex.quote(c) for c in cmd)}")
            ran = child.run(cmd, on_line=say)
            if ran.returncode != 0:
                print(f"== {case} failed ({ran.reason})", file=sys.stderr)
                failed.append(case)
                continue
            say(f"== {case} done in {ran.wall_s:.0f} s")
        rows.append(row(case, kind, h, dx, run_summary.load(folder / "summary.json")))
    return rows, failed


def main(argv=None):
    p = argument_parser()
    a, extra = p.parse_known_args(argv)
    out = Path(a.out)
    try:
        cases = [(c,) + parse_case(c, a.spacing) for c in a.cases]
        earlier = included_rows(a.include)
    except ValueError as e:
        p.error(str(e))
    rows, failed = run_cases(cases, a, extra)
    if a.dry_run:
        return 0
    now = {r["case"] for r in rows}
    rows = [r for r in earlier if r["case"] not in now] + rows
    if not rows:
        return 1
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(json.dumps(rows, indent=2) + "\n")
    fig = Path(a.figure) if a.figure else out / "thickness_study.png"
    plot(rows, fig)
    print(table(rows))
    print(f"results: {out / 'results.json'}, figure: {fig}")
    if plot_spacing(rows, out / "spacing_study.png"):
        print(f"spacing study figure: {out / 'spacing_study.png'}")
    if failed:
        print(f"failed, not in the table: {' '.join(failed)}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
