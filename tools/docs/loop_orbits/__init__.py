"""The closed loop's positioning point by shooting against runs of 10 s from rest and
against the simulated scan of section 5; docs/closed-loop.md, section 10.

settings: what both steps share; measure: `pam loop-scan --regime periodic` and the long
runs (minutes), into docs/figures/closed_loop_periodic/; render: the block, from those
files and section 5's scan alone; templates/: the prose.
`.venv/bin/python -m tools.docs.loop_orbits --help`.
"""
