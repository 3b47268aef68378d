"""The C core's small-signal response of a tube ending in a volume against Bergh and
Tijdeman's analytic one (unsteady friction and wall heat), and the same in the time
domain through pam.fmu; docs/validation.md, section 10.

settings: what both steps share; measure: the responses and the time-domain checks
(minutes), into docs/figures/bergh_tijdeman/; values and words: what the template shows,
from results.json; render: the block and the figures, from the files alone;
templates/: the prose. `.venv/bin/python -m tools.docs.bergh_tijdeman --help`.
"""
