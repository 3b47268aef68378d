"""The periodic regime by Newton shooting: the scans of docs/reproduction.md made again
by shooting and their agreement with runs simulated to 10 s; docs/periodic.md.

settings: what both steps share; measure: the scans by `pam` and the long runs
(minutes), into docs/figures/*-periodic/ and docs/figures/periodic/; render: the page,
from results.json alone; templates/: the prose. `.venv/bin/python -m tools.docs.periodic
--help`.
"""
