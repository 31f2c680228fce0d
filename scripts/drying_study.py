"""The drying study: Werribee bars and discs dried from the top (``scripts/werribee.py
--drying``, ``scripts/disc.py --drying``), against the same samples under the prescribed
shrinkage ramp.

    yade -n -x scripts/drying_study.py                 # every case (hours on two cores)
    yade -n -x scripts/drying_study.py --cases dry-h8  # one of them

Each case runs scripts/werribee.py --drying in a child YADE (as scripts/validate.py does;
a case whose summary.json exists is read, not run again, unless --redo). The prescribed-
ramp bars of the same thicknesses are read from a results.json of scripts/validate.py
(--ramp-results; by default doc/data's latest), so that the two loadings sit side by side.

The trends (what is asserted, and its tolerance):

- ``drying-top-first``: in every drying bar and disc the first crack opens in the top
  layer;
- ``drying-deepening``: the cracks start at the top and deepen as the bar dries: the
  crack depth from the top never decreases over the history, and ends deeper than it was
  when a crack first reached down from the top;
- ``drying-clock``: running the same four hours of drying over twice the mechanical time
  (duration 0.3 -> 0.6 s, a clock twice finer) leaves the cracks of the 100 mm bar where
  they were, for each of three strength fields (seeds 1, 2, 3): every crack of the finer
  clock lies within 1.5 particle spacings of one of the coarser clock's, the count over
  the three fields changes by at most one crack, and the mean spacing by at most 10 %.
  A count is an integer of two or three per field here: one crack, the smallest change
  it can show, is 14 % of the seven or so of the three fields;
- ``drying-thickness``: as for the prescribed ramp (scripts/validate.py, bar-thickness),
  on the 250 mm bars of 8, 12 and 16 mm: the count does not grow with the thickness and
  falls from 8 to 16 mm, and the mean spacing grows from 8 to 16 mm;
  ``drying-thickness-L100`` the same on the 100 mm bars;
- ``drying-disc-thickness``: as for the prescribed ramp (disc-thickness), on the discs of
  4, 8 and 16 mm dried from the top: the crack length per area and the CIF fall with the
  thickness, none is zero.

A case that has no folder in --out but a row in --previous (a results.json of this
script, by default doc/data's latest) is taken from there, with the commit it ran on, so
that a study can be completed case by case on another machine.

Outputs in --out (default out/drying-study): one folder per case, ``results.json`` (rows,
trends, commit), ``drying-study.md`` (the tables) and ``drying-curves.png``. Exits 1 when
a trend fails, 2 when a case could not run.
"""
from __future__ import annotations

import argparse
import importlib.util
import json
import sys
from pathlib import Path

_SELF = Path(__file__) if Path(__file__).name == "drying_study.py" else Path(sys.argv[0])
ROOT = _SELF.resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))

from hmsph.framework import child  # noqa: E402

_spec = importlib.util.spec_from_file_location("validate", ROOT / "scripts" / "validate.py")
validate = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(validate)

RAMP_RESULTS = ROOT / "doc" / "data" / "validate-2026-12-16.json"
PREVIOUS_RESULTS = ROOT / "doc" / "data" / "drying-study-2026-12-18.json"
SEEDS = (1, 2, 3)  # the strength fields of the clock pair
CLOCK_TOLERANCE = 0.10  # on the mean spacing
CLOCK_COUNT_TOLERANCE = 1  # crack, on the count over the fields


def cases() -> dict:
    """name -> (kind, options of scripts/werribee.py or disc.py, in their units). The bars
    of 8, 12 and 16 mm at the default length; bars of 100 mm (what two cores afford for
    the clock pair, which runs with each strength field of SEEDS); the discs of 4, 8 and
    16 mm."""
    c = {
        "dry-h8": ("bar", {"thickness": 8, "drying": None}),
        "dry-h12": ("bar", {"thickness": 12, "drying": None}),
        "dry-h16": ("bar", {"thickness": 16, "drying": None}),
        "dry-h8-L100": ("bar", {"thickness": 8, "length": 100, "drying": None}),
        "dry-h8-L100-clock0.6": ("bar", {"thickness": 8, "length": 100, "duration": 0.6, "drying": None}),
        "dry-h12-L100": ("bar", {"thickness": 12, "length": 100, "drying": None}),
        "dry-h16-L100": ("bar", {"thickness": 16, "length": 100, "drying": None}),
    }
    for seed in SEEDS[1:]:
        for name in ("dry-h8-L100", "dry-h8-L100-clock0.6"):
            kind, opts = c[name]
            c[f"{name}-seed{seed}"] = (kind, {**opts, "seed": seed})
    c.update({f"dry-disc-h{h}": ("disc", {"thickness": h, "drying": None}) for h in (4, 8, 16)})
    return validate.with_ramp(c)  # the bars dried over 0.3 s of mechanical time, the first clock


def clock_cases(duration: str) -> list:
    """The 100 mm bars of the clock pair at one mechanical time ('0.3' or '0.6'), one per
    strength field."""
    base = "dry-h8-L100" if duration == "0.3" else "dry-h8-L100-clock0.6"
    return [base] + [f"{base}-seed{s}" for s in SEEDS[1:]]


def command(yade, kind, opts, folder, threads):
    """The child command of a case; a None option is a flag."""
    flags = [k for k, v in opts.items() if v is None]
    cmd = validate.command(yade, kind, {k: v for k, v in opts.items() if v is not None}, folder, threads)
    return cmd + [f"--{k}" for k in flags]


def drying_row(case, kind, opts, folder: Path) -> dict:
    """The validation row of a case, with its drying measures and history."""
    r = validate.row_with_fields(case, kind, {k: v for k, v in opts.items() if v is not None}, folder)
    summ = json.loads((folder / "summary.json").read_text())
    d = summ["drying"]
    cols = summ["sph"]["history_columns"]
    hist = summ["sph"]["history"]
    r["drying"] = d
    r["history"] = {name: [row[k] for row in hist] for k, name in enumerate(cols)}
    return r


def check(name: str, rows: dict, needed: list) -> dict:
    """A trend's verdict: {trend, cases, passed, what, values}."""
    if name == "drying-top-first":
        depth = {c: rows[c]["drying"]["first_crack_depth_mm"] for c in needed}
        spacing = {c: rows[c]["spacing_mm"] for c in needed}
        ok = all(depth[c] is not None and depth[c] < 0.5 * spacing[c] for c in needed)
        what = "first crack in the top layer: depth of the first cracked particle below the top " + ", ".join(
            f"{c} {depth[c]:.2f} mm" if depth[c] is not None else f"{c} no crack" for c in needed
        )
        return {"trend": name, "cases": needed, "passed": ok, "what": what, "values": depth}
    if name == "drying-deepening":
        ok, parts, values = True, [], {}
        for c in needed:
            h = rows[c]["history"]
            t, depth = h["drying_time_h"], h["crack_depth_mm"]
            k = next((i for i, dd in enumerate(depth) if dd > 0), None)
            monotone = all(b >= a for a, b in zip(depth, depth[1:]))
            if k is None:
                ok = False
                values[c] = None
                parts.append(f"{c}: no crack reaches the top")
                continue
            # when a crack first reaches down from the top, and when the deepest one does
            deepest = next(i for i, dd in enumerate(depth) if dd == depth[-1])
            ok = ok and monotone and depth[-1] > depth[k]
            values[c] = {
                "first_mm": depth[k],
                "first_h": t[k],
                "end_mm": depth[-1],
                "end_reached_h": t[deepest],
                "monotone": monotone,
            }
            parts.append(
                f"{c} {depth[k]:.0f} mm at {t[k]:.2f} h -> {depth[-1]:.0f} mm at {t[deepest]:.2f} h"
                + ("" if monotone else " (not monotone)")
            )
        return {
            "trend": name,
            "cases": needed,
            "passed": ok,
            "what": "crack depth from the top, when "
            "a crack first reaches down from it -> its largest: " + ", ".join(parts),
            "values": values,
        }
    if name == "drying-clock":
        per = {}
        for duration in ("0.3", "0.6"):
            rs = [rows[c] for c in clock_cases(duration)]
            spacings = [r["transverse_spacing_mm"] for r in rs if r["transverse_spacing_mm"] is not None]
            per[duration] = {
                "counts": [r["transverse_cracks"] for r in rs],
                "mean_spacing_mm": sum(spacings) / len(spacings) if spacings else None,
                "first_crack_h": [r["drying"]["first_crack_drying_time_h"] for r in rs],
            }
        n1, n2 = sum(per["0.3"]["counts"]), sum(per["0.6"]["counts"])
        s1, s2 = per["0.3"]["mean_spacing_mm"], per["0.6"]["mean_spacing_mm"]
        dn = abs(n2 - n1) / n1 if n1 else None
        ds = abs(s2 - s1) / s1 if s1 and s2 else None
        # where the cracks are, field by field: the finer clock's cracks within 1.5
        # spacings of one of the coarser clock's
        places, placed = [], True
        for fast, slow in zip(clock_cases("0.3"), clock_cases("0.6")):
            a, b = rows[fast].get("crack_positions_mm"), rows[slow].get("crack_positions_mm")
            if a is None or b is None:
                placed = False
                places.append(f"{fast}: crack places not recorded")
                continue
            near = 1.5 * rows[fast]["spacing_mm"]
            matched = sum(1 for x in b if any(abs(x - y) <= near for y in a))
            placed = placed and matched == len(b)
            places.append(f"{_fmt_mm(a)} -> {_fmt_mm(b)} mm ({matched} of {len(b)} within {near:g} mm)")
        ok = (
            n1 > 0
            and abs(n2 - n1) <= CLOCK_COUNT_TOLERANCE
            and ds is not None
            and ds <= CLOCK_TOLERANCE
            and placed
        )
        pct = validate._pct
        fields = ", ".join(map(str, SEEDS))
        what = (
            f"mechanical time of the drying 0.3 -> 0.6 s, strength fields {fields}: counts "
            f"{per['0.3']['counts']} -> {per['0.6']['counts']}, {n1} -> {n2} cracks in all ({pct(dn)}; "
            f"tolerance {CLOCK_COUNT_TOLERANCE} crack); mean spacing {_num(s1)} -> {_num(s2)} mm ({pct(ds)}; "
            f"tolerance {CLOCK_TOLERANCE:.0%}); crack places (every crack of the finer clock where one "
            f"of the coarser's is) " + ", ".join(places)
        )
        values = {**per, "count_change": dn, "spacing_change": ds, "places": places, "placed": placed}
        return {"trend": name, "cases": needed, "passed": ok, "what": what, "values": values}
    if name in ("drying-thickness", "drying-thickness-L100", "drying-disc-thickness"):
        ramp_trend = "disc-thickness" if name == "drying-disc-thickness" else "bar-thickness"
        v = validate.check(ramp_trend, rows, needed)
        v["trend"] = name
        return v
    raise ValueError(f"unknown trend {name!r}")


BARS = ["dry-h8", "dry-h12", "dry-h16"]
BARS_L100 = ["dry-h8-L100", "dry-h12-L100", "dry-h16-L100"]
DISCS = ["dry-disc-h4", "dry-disc-h8", "dry-disc-h16"]


def trends() -> dict:
    return {
        "drying-top-first": BARS + BARS_L100 + DISCS,
        "drying-deepening": BARS + BARS_L100,
        "drying-clock": clock_cases("0.3") + clock_cases("0.6"),
        "drying-thickness": BARS,
        "drying-thickness-L100": BARS_L100,
        "drying-disc-thickness": DISCS,
    }


with_previous = validate.with_previous


def ramp_rows(path: Path) -> tuple:
    """The prescribed-ramp bars of 8, 12 and 16 mm (and the 100 mm one) and discs of 4, 8
    and 16 mm from a validate.py results.json, and its commit."""
    if not path.is_file():
        return {}, None
    data = json.loads(path.read_text())
    keep = ("bar-h8", "bar-h12", "bar-h16", "bar-h8-L100", "disc-h4", "disc-h8", "disc-h16")
    rows = {r["case"]: r for r in data["rows"] if r["case"] in keep}
    return rows, data.get("commit")


def _bar(r) -> str:
    if r.get("kind") == "disc":
        return f"disc, {r['thickness_mm']:g} mm thick"
    return f"{r['thickness_mm']:g} x {float((r.get('options') or {}).get('length', 250)):g} mm"


def _fmt_mm(xs) -> str:
    return "[" + ", ".join(f"{x:.0f}" for x in xs) + "]"


def _num(v, fmt="{:.1f}"):
    return "-" if v is None else fmt.format(v)


def markdown(rows: dict, ramp: dict, ramp_commit, verdicts: list, head: str) -> str:
    earlier = sorted({r["from_results"] for r in rows.values() if r.get("from_results")})
    lines = [
        f"Cases and trends of `scripts/drying_study.py`, commit {head}; the prescribed ramp from "
        f"`scripts/validate.py` at commit {ramp_commit}."
        + (
            f" The rows marked * are those of the earlier study of commit {', '.join(earlier)}."
            if earlier
            else ""
        ),
        "",
        "| bar (thickness x length) | loading | count | mean spacing [mm] | CIF "
        "| first crack: mean GWC [%] / drying [h] / depth [mm] "
        "| end: GWC mean / top / bottom [%] | crack depth at the end [mm] | evaporated [g] "
        "| crack faces / top area |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for case, r in rows.items():
        d = r["drying"]
        faces = d["crack_face_area_m2"] / d["drying_surface_m2"] if d["drying_surface_m2"] else None
        seed = (r.get("options") or {}).get("seed", 1)
        field = f", field {seed}" if seed != 1 else ""
        mark = "*" if r.get("from_results") else ""
        count = _num(r["transverse_cracks"], "{}")
        lines.append(
            f"| {_bar(r)}{mark} | drying, {r['duration_s']:g} s{field} | {count} "
            f"| {_num(r['transverse_spacing_mm'])} | {_num(r['cif'], '{:.3f}')} "
            f"| {_num(d['first_crack_gwc_pct'], '{:.2f}')} / "
            f"{_num(d['first_crack_drying_time_h'], '{:.2f}')} / {_num(d['first_crack_depth_mm'])} "
            f"| {d['final_mean_gwc_pct']:.1f} / {d['final_top_gwc_pct']:.1f} / "
            f"{d['final_bottom_gwc_pct']:.1f} "
            f"| {d['final_crack_depth_mm']:.1f} | {1e3 * d['evaporated_kg']:.1f} | {_num(faces, '{:.2f}')} |"
        )
    for case, r in ramp.items():
        loading = "prescribed ramp, top to bottom" if r.get("kind") == "disc" else "ramp to -5 %"
        lines.append(
            f"| {_bar(r)} | {loading}, {r.get('duration_s', 0.3):g} s "
            f"| {_num(r['transverse_cracks'], '{}')} "
            f"| {_num(r['transverse_spacing_mm'])} | {_num(r['cif'], '{:.3f}')} | - | - | - | - | - |"
        )
    lines += ["", "| trend | passed | what |", "|---|---|---|"]
    lines += [f"| {v['trend']} | {'yes' if v['passed'] else 'no'} | {v['what']} |" for v in verdicts]
    return "\n".join(lines) + "\n"


def plot(rows: dict, path: Path):
    """Mean water content and crack depth against drying time, every case."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 4))
    FigureCanvasAgg(fig)
    a, b = fig.subplots(1, 2)
    for case, r in rows.items():
        h = r["history"]
        a.plot(h["drying_time_h"], h["mean_gwc_pct"], label=case)
        b.plot(h["drying_time_h"], h["crack_depth_mm"], label=case)
    a.set_xlabel("drying time [h]")
    a.set_ylabel("mean water content [%]")
    b.set_xlabel("drying time [h]")
    b.set_ylabel("crack depth from the top [mm]")
    for ax in (a, b):
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def argument_parser():
    p = argparse.ArgumentParser(prog="drying_study.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="out/drying-study", help="output folder (default %(default)s)")
    p.add_argument("--cases", nargs="+", default=None, help="run only these cases (default: all)")
    p.add_argument("--yade", default=None, help="the yade to run the cases with (default: the build's)")
    p.add_argument("--threads", type=int, default=2, help="threads of each case (default 2)")
    p.add_argument("--redo", action="store_true", help="run cases whose summary.json exists again")
    p.add_argument("--ramp-results", default=str(RAMP_RESULTS), help="validate.py results of the ramp bars")
    p.add_argument(
        "--previous",
        default=str(PREVIOUS_RESULTS),
        help="results.json of an earlier study: the rows of cases with no folder in --out "
        "(default %(default)s)",
    )
    p.add_argument("--dry-run", action="store_true", help="print the commands only")
    return p


def main(argv=None) -> int:
    a = argument_parser().parse_args(argv)
    all_cases = cases()
    wanted = a.cases or list(all_cases)
    unknown = [c for c in wanted if c not in all_cases]
    if unknown:
        argument_parser().error(f"unknown case(s) {', '.join(unknown)}; known: {', '.join(all_cases)}")
    out = Path(a.out)
    yade = child.yade_command(a.yade)
    head = validate.commit()
    rows, failed = validate.run_cases(
        all_cases,
        wanted,
        out,
        lambda kind, opts, folder: command(yade, kind, opts, folder, a.threads),
        lambda case, kind, opts, folder: drying_row(case, kind, opts, folder),
        redo=a.redo,
        dry_run=a.dry_run,
    )
    if a.dry_run:
        return 0
    rows = with_previous(rows, all_cases, Path(a.previous), failed)
    ramp, ramp_commit = ramp_rows(Path(a.ramp_results))
    verdicts = [check(n, rows, need) for n, need in trends().items() if all(c in rows for c in need)]
    out.mkdir(parents=True, exist_ok=True)
    result = {"commit": head, "ramp_commit": ramp_commit, "rows": list(rows.values()), "trends": verdicts}
    (out / "results.json").write_text(json.dumps(result, indent=1) + "\n")
    text = markdown(rows, ramp, ramp_commit, verdicts, head)
    (out / "drying-study.md").write_text(text)
    if rows:
        plot(rows, out / "drying-curves.png")
    print(text)
    return validate.report(verdicts, failed)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
