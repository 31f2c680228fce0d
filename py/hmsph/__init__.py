"""hmsph: Fracturing SPH particles for desiccation cracking of clay, as a YADE plugin.

Importing this package loads nothing compiled and never imports yade. The pure-Python
modules are loaded on first use:

- ``hmsph.samples``   -- sample geometry (Werribee bar, disc) as numpy arrays, SI units;
- ``hmsph.materials`` -- Werribee clay and the disc material, SI units;
- ``hmsph.analysis``  -- crack maps and CIAS-style crack measures from particle data
  (a package: maps, skeleton, measures);
- ``hmsph.plots``     -- PNG figures of crack maps (matplotlib, Agg canvas);
- ``hmsph.framework`` -- what every run shares: option checks, progress, memory, the
  PyRunner callbacks, threads, yade-batch and output folders, child YADE runs, the
  summary and its JSON.

The modules that build and run scenes (they import yade only when they do, so they
load anywhere; their scenes need a ``yade`` session with the plugin):

- ``hmsph.scene``   -- SPH particles, materials and the engine list of a scene;
- ``hmsph.runs``    -- the desiccation runs of scripts/werribee.py and scripts/disc.py;
- ``hmsph.dem``     -- the bonded-sphere DEM bar of scripts/dem_werribee.py (a package:
  defaults, calibration, scene, drying, tension, cli);
- ``hmsph.compare`` -- DEM against SPH on the same bar (scripts/compare.py), run in
  their own YADE processes or read from their outputs.
"""

import importlib

__all__ = ["samples", "materials", "analysis", "plots", "framework"]

_PURE_MODULES = frozenset(__all__)


def __getattr__(name):
    # PEP 562: load a pure-Python submodule the first time hmsph.<name> is used.
    if name in _PURE_MODULES:
        module = importlib.import_module(f"{__name__}.{name}")
        globals()[name] = module
        return module
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
