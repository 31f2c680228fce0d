"""Boots Debian's YADE inside pytest (Debian's /usr/bin/python3), from the build
tree's prefix, so that libhmsph.so and the test-only probe plugin are loaded.

ctest sets YADE_PREFIX (the build tree's yade-prefix) and PYTHONPATH (YADE's Python
directory and the project's py/). Every test gets a fresh scene."""
import os

import pytest

if "YADE_PREFIX" not in os.environ:
    raise RuntimeError(
        "tests/yade must run through ctest (it sets YADE_PREFIX to the build tree's YADE prefix)"
    )

import yade  # noqa: E402, F401  (boots YADE: loads every plugin of the prefix)
from yade import O  # noqa: E402


def _stop_and_reset():
    # A test may leave the simulation running in the background (O.run() without wait);
    # O.reset() while a PyRunner waits for the GIL would deadlock, so pause first (pause
    # releases the GIL and waits for the loop to stop).
    if O.running:
        O.pause()
    O.reset()


@pytest.fixture(autouse=True)
def fresh_scene():
    _stop_and_reset()
    yield
    _stop_and_reset()


@pytest.fixture
def tmp_scene_file(tmp_path):
    return lambda suffix: str(tmp_path / ("scene" + suffix))


_MEASURES = {}


@pytest.fixture
def measured(request):
    """Records a measured value of a validation test: measured(name, value). At the end of
    the session they are written to validation-measures.json in the working directory
    (ctest: the build directory), the source of the figures in doc/validation.md."""

    def record(name, value):
        _MEASURES[f"{request.node.name}: {name}"] = value

    return record


def pytest_sessionfinish(session, exitstatus):
    if _MEASURES:
        import json

        with open("validation-measures.json", "w") as f:
            json.dump(_MEASURES, f, indent=1, sort_keys=True)
