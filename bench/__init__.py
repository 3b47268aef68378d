"""The performance benchmark of pam.fmu: how fast the core, the FMUs and the scans are,
and where the time goes. Not a test; CI does not run it. From the repository's root,
after the README's setup command:

    .venv/bin/python -m bench [--quick] [--write docs/performance.md] [--skip SECTION ...]
    .venv/bin/python -m bench.periodic [--reps 3] [--skip-n32] [--profile]
    .venv/bin/python -m bench.loop_scan [--points 100] [--container-points 8]
    .venv/bin/python -m bench.calibration [--reps 3]
    .venv/bin/python -m bench.sensitivities [--reps 5]

The first prints the whole report (docs/performance.md holds the latest, written by
--write); the others print their sections on their own.

What every section shares, each module importing only those before it:

- builds: paths, programs, a Python snippet in a fresh process against a chosen core
  library, the CMake variants of the build, the C master of c_master.c
- timing: medians of repeated calls, calls side by side, CPU seconds in worker
  processes, cProfile's top lines
- core_runs: the core and the scipy reference on one run, against tight references;
  a ladder of solver settings
- report: the machine description, Markdown tables, the targets, the report itself

The sections, each a module named for what it measures: one_cell (method, order and
tolerance at N = 1, against scipy; the paper's cases), segmented_lines (the same at
N = 32; the lines' fastest modes), engines (every engine at the FMU's defaults; the
memory of one instance), wine (win64 under wine against linux64), instructions (where
the instructions go, from callgrind), physics_options (what each physics option costs),
solver_studies (band against dense LU, the error-test failures, the regularisation
width), commands (`pam scan` and `pam --help` in fresh processes), periodic_methods,
periodic and loop_scan (the periodic regime against the simulated one), sensitivities
(the fit's finite-difference Jacobian against CVODES's forward sensitivities, from the
program of sensitivities.c), calibration (`pam fit` and the uncertainty scan, timed). A
section imports the shared modules and the pam package's public interfaces, periodic also
periodic_methods and loop_scan, calibration also sensitivities; the entry
(bench.__main__) imports the sections.
"""
