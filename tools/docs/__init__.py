"""The generators of docs/: one subpackage per family of measured pages and sections,
each in three steps that only meet in files: its measurement writes data files (CSV and
JSON under docs/figures/<family>/), its rendering reads only those and writes the
Markdown and the figures, and the prose is in Jinja2 templates beside the code
(templates/), the Python computing only the values they show. What both steps share
(parameters, paths, labels) is the family's settings module.

- validation: docs/validation.md, sections 1-9 (the segmented lines against analytic
  acoustics);
- bergh_tijdeman: its section 10 (unsteady friction and wall heat);
- ablation: its sections 11 and 12 (the orifice laws, what the new physics changes);
- periodic: docs/periodic.md (the periodic regime by shooting);
- loop_orbits: docs/closed-loop.md, section 10 (the closed loop by shooting).

Each runs as `.venv/bin/python -m tools.docs.<family>` from the repository's root
(`--render-only` renders from the committed data alone); tests/tools/test_docs_generated.py
renders every family from its committed data and compares the pages with docs/.
blocks: the marked blocks that several families write into one page; templating: the
Jinja2 environment they share; figures: the matplotlib canvas they draw on.
"""
