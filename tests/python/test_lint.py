"""flake8 passes on the Python code (py/, scripts/, tests/, bench/) with the settings of
.flake8 (line length 110, black's slices): no unused imports or names, no undefined
names, no line longer than 110 characters; and black (pyproject.toml) leaves it as it is."""
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_flake8_passes():
    p = subprocess.run(
        [sys.executable, "-m", "flake8", "py", "scripts", "tests", "bench"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert (
        "No module named flake8" not in p.stderr
    ), "install flake8 (Debian package flake8, .ci/apt-packages.txt)"
    assert p.returncode == 0, p.stdout[-5000:] + p.stderr[-2000:]


def test_black_leaves_the_code_as_it_is():
    black = shutil.which("black")
    assert black, "install black (Debian package black, .ci/apt-packages.txt)"
    p = subprocess.run(
        [black, "--check", "py", "scripts", "tests", "bench"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    # black reports the files it would change on stderr; run `black py scripts tests bench`
    assert p.returncode == 0, p.stderr[-5000:]
