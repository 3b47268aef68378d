"""The closed loop's scan by shooting: `pam loop-scan --points 32 --regime periodic` into
docs/figures/closed_loop_periodic/, and every one of its loops run for LONG seconds from
rest (the units in process, at the orbits' tolerance) as the reference (long_runs.csv,
results.json). A few minutes on two cores.
"""

from __future__ import annotations

import contextlib
import io
import json
import time

from pam.cli import main as pam
from pam.engine import Executor, map_ordered
from pam.loop import STEP, Task, long_job, scan_configs
from pam.studies import write_columns
from tools import REPO
from tools.docs.loop_orbits.settings import LONG, OUT, TAGS, read


def measure(where: Executor) -> None:
    """The scan by shooting and its reference runs, into OUT."""
    began = time.perf_counter()
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        pam(["loop-scan", "--points", "32", "--regime", "periodic", "--no-progress",
             "--workers", str(where.workers), "--out", str(OUT)])
    wall = time.perf_counter() - began
    values = read(OUT / "loop_scan.csv")["n"]
    tasks = [Task({**config, "n": float(n)}, LONG, STEP, "core")
             for _, _, config in scan_configs() for n in values]
    began = time.perf_counter()
    runs = map_ordered(long_job, tasks, where, "long runs")
    long_wall = time.perf_counter() - began
    columns: dict[str, object] = {"n": values}
    for i, key in enumerate(scan_configs()):
        part = runs[i * len(values):(i + 1) * len(values)]
        tag = TAGS[key[:2]]
        columns[f"{tag}_vibration"] = [p.vibration for p in part]
        columns[f"{tag}_x_inf"] = [p.x_inf for p in part]
        columns[f"{tag}_periodic"] = [float(p.periodic) for p in part]
    write_columns(OUT / "long_runs.csv", columns, fmt="%.17g")
    (OUT / "results.json").write_text(json.dumps(
        {"scan_wall_s": wall, "long_wall_s": long_wall, "workers": where.workers,
         "printed": printed.getvalue().replace(str(REPO) + "/", "").splitlines()},
        indent=1))
