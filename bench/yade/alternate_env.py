"""Two code paths of one plugin, timed alternately in one YADE session.

Between two YADE processes this machine's speed moves by up to 20 %, more than most changes
buy. A trial build that switches a code path on an environment variable (read by the plugin
once per step, e.g. in SphStressEngine::action) can instead be timed in one process: this
script builds the benchmark's SPH bar once, then runs windows of steps with the variable
unset (A) and set (B), in the order A B, B A, A B, ..., and prints the mean step time of each
window and of each mode.

    build/yade-hmsph -j2 -n -x bench/yade/alternate_env.py --variable HMSPH_TRIAL \\
        --particles 272642 --rounds 5 --window 4

A plugin that reads no such variable runs the same code in both modes: the difference
between A and B is then the noise of the method.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

_SELF = Path(__file__) if Path(__file__).name == "alternate_env.py" else Path(sys.argv[0])
sys.path.insert(0, str(_SELF.resolve().parent))

import bench_sph_vs_dem as bench  # noqa: E402


def parse(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--variable", required=True, help="environment variable that mode B sets to 1")
    p.add_argument("--particles", type=int, default=50000, help="bodies of the SPH bar (default 50000)")
    p.add_argument("--rounds", type=int, default=5, help="windows of each mode (default 5)")
    p.add_argument("--window", type=int, default=4, help="timed steps per window (default 4)")
    p.add_argument("--warmup", type=int, default=3, help="steps before the first window (default 3)")
    a = p.parse_args(argv)
    if a.particles < 100 or a.rounds < 1 or a.window < 1 or a.warmup < 0:
        p.error("--particles must be >= 100, --rounds and --window >= 1, --warmup >= 0")
    if not a.variable or "=" in a.variable:
        p.error("--variable must be a name without '='")
    return a


def main(argv):
    a = parse(argv)
    from yade import O

    args = bench.parse_args(["--particles", str(a.particles), "--models", "sph"])
    bench.build_sph(a.particles, args, print)
    bench.first_step("sph", args)
    O.run(a.warmup, True)
    times = {"A": [], "B": []}
    for r in range(a.rounds):
        for mode in ("A", "B") if r % 2 == 0 else ("B", "A"):
            if mode == "B":
                os.environ[a.variable] = "1"
            else:
                os.environ.pop(a.variable, None)
            O.run(1, True)  # the first step in the new mode is not timed
            t0 = time.perf_counter()
            O.run(a.window, True)
            ms = 1e3 * (time.perf_counter() - t0) / a.window
            times[mode].append(ms)
            state = "set" if mode == "B" else "unset"
            print(f"round {r + 1} {mode} ({a.variable} {state}): {ms:.1f} ms/step", flush=True)
    os.environ.pop(a.variable, None)
    for mode, v in times.items():
        print(f"{mode}: {' '.join(f'{x:.1f}' for x in v)}  mean {sum(v) / len(v):.1f} ms/step", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
