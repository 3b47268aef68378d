"""The ablation: what each new piece of physics (converged lines, unsteady friction and
wall heat, choked ISO 6358 orifices, valve switching) changes in Model 1 against Model 2,
for the paper's cases and a scan of n; docs/validation.md, sections 11 and 12.

settings: what both steps share; measure: the runs (hours), each written to
docs/figures/ablation/ as it is made; values and words: what the templates show, from
those files; figures: the charts; render: the blocks and the figures, from the files
alone; templates/: the prose. `.venv/bin/python -m tools.docs.ablation --help`.
"""
