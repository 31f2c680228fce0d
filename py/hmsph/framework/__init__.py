"""The run framework: what every run of hmsph shares (the SPH runs of
:mod:`hmsph.runs`, the DEM runs of :mod:`hmsph.dem`, :mod:`hmsph.compare`,
``scripts/thickness_study.py`` and ``bench/yade/bench_sph_vs_dem.py``).

One module, one job:

- :mod:`~hmsph.framework.checks` -- option checks (ValueError naming the option).
"""
