"""The build tree's YADE prefix: what yade-batch needs to run jobs with this build."""
import os
import subprocess
from pathlib import Path


def test_build_prefix_has_the_yade_executable_yade_batch_starts():
    # yade-batch runs $YADE_PREFIX/bin/yade-double for every job
    exe = Path(os.environ["YADE_PREFIX"]) / "bin" / "yade-double"
    assert exe.is_file() and os.access(exe, os.X_OK), exe
    out = subprocess.run([str(exe), "--version"], capture_output=True, text=True, timeout=120).stdout
    assert "2023.02a" in out, out
