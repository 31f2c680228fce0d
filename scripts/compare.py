"""DEM versus SPH on the same drying Werribee bar: `yade scripts/compare.py [options]`.

Runs scripts/werribee.py (Fracturing SPH) and scripts/dem_werribee.py (YADE's JCFpm
DEM) with the same options, each in its own YADE process, one after the other, and
passes their progress lines through; or, with `--from-outputs SPH_DIR DEM_DIR`, reads
their saved outputs. Then prints a side-by-side table and writes comparison.md,
comparison.json and comparison.png (the two crack maps) to --out (default
out/compare-h<h>-dx<dx>). Lengths in mm; `yade scripts/compare.py --help` lists the
options. The logic: py/hmsph/compare.py; the measured comparison: doc/validation.md.
"""
import os
import sys

# Under `yade script.py`, __file__ may be YADE's launcher; the script is sys.argv[0].
_script = next(
    (
        f
        for f in (globals().get("__file__"), sys.argv[0] if sys.argv else None)
        if f and os.path.basename(f) == "compare.py"
    ),
    None,
)
_here = os.path.dirname(os.path.abspath(_script)) if _script else os.getcwd()
_py = os.path.join(os.path.dirname(_here), "py")
if os.path.isdir(os.path.join(_py, "hmsph")) and _py not in sys.path:
    sys.path.insert(0, _py)

import hmsph.compare  # noqa: E402

comparison = hmsph.compare.main(sys.argv[1:])
