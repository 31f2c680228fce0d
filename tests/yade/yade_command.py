"""The command that starts a YADE with this build's plugin, for tests that run scripts
in a YADE process of their own."""
from hmsph.framework import child


def yade_command():
    """The yade of hmsph's child runs (hmsph.framework.child.yade_command): under ctest
    the build tree's yade-hmsph wrapper, next to YADE_PREFIX."""
    return child.yade_command()
