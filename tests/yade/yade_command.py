"""The command that starts a YADE with this build's plugin, for tests that run scripts
in a YADE process of their own."""
import os
import sys
from pathlib import Path


def yade_command():
    """The build tree's yade-hmsph wrapper (next to the prefix), else Debian's yade with
    this environment (YADE_PREFIX and PYTHONPATH set by ctest)."""
    wrapper = Path(os.environ["YADE_PREFIX"]).parent / "yade-hmsph"
    if wrapper.is_file():
        return [str(wrapper)]
    return [sys.executable, "/usr/bin/yade"]
