"""The project's own Python tooling, run from the repository's root and not shipped with
the pam distribution (python/):

- kernels: fits the core's wall kernels and writes c_src/pam/pam_kernels.c
  (`.venv/bin/python -m tools.kernels`);
- traces: the regression traces of tests/data/ from the scipy reference
  (`.venv/bin/python -m tools.traces`);
- pack_loop: the closed loop as build/loop.ssp and build/loop.fmu
  (`.venv/bin/python -m tools.pack_loop`);
- docs: the generators of the measured pages and sections of docs/, one subpackage per
  family (tools/docs/__init__.py lists them).

They use pam only through its subpackages' public interfaces, as the benchmark does
(tests/architecture/test_layers.py checks that).
"""

from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
"""The repository's root: where the tools read and write."""
