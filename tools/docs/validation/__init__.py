"""The segmented lines against analytic acoustics: resonances, the front, conservation,
the convergence in N of every paper case, the one-cell model against the converged one,
the resonance map, the cost and the profiles; docs/validation.md, sections 1-9 (the
page itself: the sections other families write are blocks it keeps).

settings: what both steps share; measure: every number (minutes), into
docs/figures/validation/results.json, and the CSVs and profiles beside it; values:
what the template shows; figures: the other figures; render: the page and figures,
from the files alone; templates/: the prose. `.venv/bin/python -m tools.docs.validation
--help`.
"""
