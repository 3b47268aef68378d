"""The pam package installed the way a user installs it: `pip install` (not editable,
no index, no build isolation) of a copy of python/ into a fresh folder, for the tests
that run an installed copy from a folder outside the checkout."""

import shutil
import subprocess
import sys
from pathlib import Path

import pam


def install_copy(tmp_path: Path) -> tuple[Path, Path]:
    """Installs a copy of the package into tmp_path/site; returns that folder and an
    empty one to run from, tmp_path/elsewhere."""
    source = tmp_path / "source"  # a copy, so that the build leaves the checkout alone
    shutil.copytree(Path(pam.__file__).parents[1], source,
                    ignore=shutil.ignore_patterns("*.egg-info", "__pycache__", "build"))
    site = tmp_path.resolve() / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-index",
                    "--no-build-isolation", "--target", str(site), str(source)],
                   check=True, capture_output=True, text=True, cwd=tmp_path)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    return site, elsewhere
