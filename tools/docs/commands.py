"""`pam` commands as the measured pages run them: in process, their printed output kept
(with the repository's path taken out) for the page to quote, their wall time measured."""

from __future__ import annotations

import contextlib
import io
import os
import time

from pam.cli import main as pam
from tools import REPO


def cli(args: list[str]) -> tuple[str, float]:
    """One `pam` command, its printed output and wall time."""
    out = io.StringIO()
    began = time.perf_counter()
    with contextlib.redirect_stdout(out):
        status = pam(args)
    if status:
        raise SystemExit(f"pam {' '.join(args)} failed with status {status}")
    # the folders relative to the repository: no machine's paths in the committed files
    return out.getvalue().replace(f"{REPO}{os.sep}", ""), time.perf_counter() - began
