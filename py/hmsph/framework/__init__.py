"""The run framework: what every run of hmsph shares (the SPH runs of
:mod:`hmsph.runs`, the DEM runs of :mod:`hmsph.dem`, :mod:`hmsph.compare`,
``scripts/thickness_study.py`` and ``bench/yade/bench_sph_vs_dem.py``).

One module, one job:

- :mod:`~hmsph.framework.checks` -- option checks (ValueError naming the option);
- :mod:`~hmsph.framework.progress` -- flushed progress lines, time left, their period;
- :mod:`~hmsph.framework.memory` -- peak memory of this process or of a child;
- :mod:`~hmsph.framework.callbacks` -- the callables YADE's PyRunner engines call, by
  name;
- :mod:`~hmsph.framework.threads` -- the threads a run asks for, YADE restarted once
  with -jN for them;
- :mod:`~hmsph.framework.batch` -- yade-batch jobs: the table line as option defaults,
  the line's description;
- :mod:`~hmsph.framework.outputs` -- output folders: default names, one batch-folder
  policy;
- :mod:`~hmsph.framework.child` -- child YADE runs: which yade, the script's command
  line, running it with its output passed on;
- :mod:`~hmsph.framework.summary` -- the summary's shared keys (``summary.json``) and
  its JSON I/O.

None of them imports YADE when loaded.
"""

__all__ = ["batch", "callbacks", "checks", "child", "memory", "outputs", "progress", "summary", "threads"]

from hmsph.framework import batch, callbacks, checks, child, memory, outputs, progress, summary, threads
