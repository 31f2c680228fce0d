"""Per-engine time of a window of steps of a Werribee bar, from YADE's own timing.

    build/yade-hmsph -j2 -n -x bench/yade/engine_times.py --threads 2 --first 1500 --last 1800 \\
        --json /tmp/times.json [-- werribee.py options, e.g. --thickness 16 --spacing 1.4]

Builds the bar as `scripts/werribee.py` does (its defaults but the 0.3 s ramp of the
measurements in doc/performance.md, VTK off), runs to step
--first untimed, then steps --first to --last with `O.timingEnabled` and prints each
engine's time per step (Engine.execTime), their sum and the wall time per step, then
the interactions at the end by kind (real; candidates of the collider within the kernel
support, those cut by a fracture and any other, and beyond it). Steps
1500-1800 of the 8 mm bar at that ramp are in its cracking phase (some 4700 particles cracked,
2300 fully fractured). Run two plugins one after the other, alternating, to compare them:
on a shared machine only runs taken side by side compare.
"""
import argparse
import json
import os
import sys
import time

# inside yade -x, __file__ is the yade launcher and sys.argv[0] the script
_SCRIPT = __file__ if os.path.basename(__file__) == "engine_times.py" else sys.argv[0]
HERE = os.path.dirname(os.path.abspath(_SCRIPT))

try:
    import hmsph.runs
except ImportError:  # a source checkout: the package is in ../../py
    sys.path.insert(0, os.path.join(HERE, "..", "..", "py"))
    import hmsph.runs
import hmsph.framework.summary  # noqa: E402


def parse(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--threads", type=int, default=2, help="OpenMP threads (give yade as many, -jN)")
    p.add_argument("--first", type=int, default=1500, help="first timed step (default %(default)d)")
    p.add_argument("--last", type=int, default=1800, help="one past the last timed (default %(default)d)")
    p.add_argument("--json", help="write the times to this file")
    p.add_argument("bar", nargs=argparse.REMAINDER, help="options of scripts/werribee.py, after --")
    o = p.parse_args(argv)
    if o.first < 0 or o.last <= o.first:
        p.error(f"--first {o.first} and --last {o.last}: need 0 <= first < last")
    if o.threads < 1:
        p.error(f"--threads must be >= 1, got {o.threads}")
    o.bar = [a for a in o.bar if a != "--"]
    return o


def interaction_kinds(O):
    """The interactions by kind: real (SPH pairs), and the collider's candidates that are
    not: within the kernel support and cut by a fracture, within it for another reason
    (none is expected at the end of a step), or beyond it."""
    kinds = {"real": 0, "cut": 0, "other": 0, "beyond": 0}
    for i in O.interactions.all():
        if i.isReal:
            kinds["real"] += 1
            continue
        b1, b2 = O.bodies[i.id1], O.bodies[i.id2]
        support = b1.shape.smoothingLength + b2.shape.smoothingLength
        if (b1.state.pos - b2.state.pos).norm() >= support:
            kinds["beyond"] += 1
        elif i.id2 in b1.state.severed or i.id1 in b2.state.severed:
            kinds["cut"] += 1
        else:
            kinds["other"] += 1
    return kinds


def main(argv):
    from yade import O

    o = parse(argv)
    out = "/tmp/hmsph-engine-times"
    opts = hmsph.runs.parse_options(
        "bar", ["--threads", str(o.threads), "--vtk-frames", "0", "--duration", "0.3", "--out", out] + o.bar
    )
    setup = hmsph.runs.prepare("bar", opts)
    if setup.steps_estimate < o.last:
        raise SystemExit(f"--last {o.last}: the run has some {setup.steps_estimate} steps only")
    run = hmsph.runs.build(setup)
    if o.first > 0:  # O.run(0) would not stop
        O.run(o.first, True)
    O.timingEnabled = True
    for e in O.engines:
        e.execTime = 0
    stress = next(e for e in O.engines if e.__class__.__name__ == "SphStressEngine")
    collections, added = stress.nPairCollections, stress.nPairsAdded
    start = time.time()
    O.run(o.last - o.first, True)
    wall = time.time() - start
    n = o.last - o.first
    collections = stress.nPairCollections - collections
    added = stress.nPairsAdded - added
    engines = {(e.label or e.__class__.__name__): e.execTime / 1e6 / n for e in O.engines}
    for name, ms in engines.items():
        print(f"{name:<24s} {ms:8.2f} ms/step")
    total = sum(engines.values())
    print(
        f"{'sum':<24s} {total:8.2f} ms/step; wall {wall * 1e3 / n:.2f} ms/step; "
        f"{len(O.interactions)} interactions, {len(O.bodies)} bodies"
    )
    print(
        f"pair list collected anew in {collections} of the {n} steps (kept in the others); "
        f"{added} pairs made added to the kept list"
    )
    kinds = interaction_kinds(O)
    print(
        "interactions at the end: {real} real, {cut} cut within the support, {other} other within it, "
        "{beyond} beyond it".format(**kinds)
    )
    if o.json:
        with open(o.json, "w") as f:
            record = {
                "commit": hmsph.framework.summary.commit(HERE),
                "plugin": run.plugin,
                "threads": o.threads,
                "steps": [o.first, o.last],
                "bar": o.bar,
                "ms_per_step": engines,
                "sum_ms_per_step": total,
                "wall_ms_per_step": wall * 1e3 / n,
                "interactions": len(O.interactions),
                "bodies": len(O.bodies),
                "interaction_kinds": kinds,
                "pair_collections": collections,
                "pairs_added": added,
            }
            json.dump(record, f, indent=1)


if __name__ == "__main__":
    main(sys.argv[1:])
