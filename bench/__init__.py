"""The performance benchmark of pam.fmu: how fast the core, the FMUs and the scans are,
and where the time goes. Not a test; CI does not run it. From the repository's root,
after the README's setup command:

    .venv/bin/python -m bench [--quick] [--write docs/performance.md] [--skip SECTION ...]
    .venv/bin/python -m bench.periodic [--reps 3] [--skip-n32] [--profile]
    .venv/bin/python -m bench.loop_scan [--points 100] [--container-points 8]

The first prints the whole report (docs/performance.md holds the latest); the other two
print their regime benchmarks on their own. The helpers every section shares (timing
with medians, the machine description, Markdown tables, the core library in a fresh
process, CMake variants of the build) are in bench.toolkit; a section imports them and
the pam package's public interfaces, and the entry (bench.__main__) imports the
sections.
"""
