"""The calibration page's measurements, into docs/figures/calibration/:

- the worked example: the page's `pam rig`, `pam fit` and `pam scan --uncertainty`
  commands run as they are printed there (their files under calibration-example/,
  their printed output in results.json);
- the model-form study: the truth's traces at the training frequency and three others
  (the fullest physics, N = 64: minutes each), the two coarse models fitted to the
  training trace, their predictions of the other three, and the 200-point band scans
  of the truth and of each coarse model, fitted and at its datasheet values (the
  truth's scan is hours on two cores, in resumable batches).

Each piece is skipped when its file is there, unless --again names it.
"""

from __future__ import annotations

import datetime
import json
import os
import platform
import time
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from pam import calibration as cal
from pam.engine import Executor, params
from pam.studies import ScanResult, scan_pairs, write_columns
from tools.docs.calibration.settings import (
    CHUNK,
    COARSE,
    DUTY,
    EXAMPLE_COMMANDS,
    FREQUENCIES,
    OUT,
    POINTS,
    RESULTS,
    SEED,
    TRAIN,
    TRUTH,
    TRUTH_RTOL,
)
from tools.docs.commands import cli
from tools.docs.regime_runs import compare_resumable, settings_for


def _results() -> dict:
    return json.loads(RESULTS.read_text()) if RESULTS.exists() else {}


def _save(key: str, value: object) -> None:
    results = _results()
    results[key] = value
    RESULTS.write_text(json.dumps(results, indent=1, sort_keys=True) + "\n")


def example() -> None:
    """The page's commands, from OUT, as a user runs them from any folder."""
    printed = []
    here = Path.cwd()
    os.chdir(OUT)
    try:
        for name, args in EXAMPLE_COMMANDS.items():
            text, wall = cli(args)
            printed.append({"name": name, "args": args, "printed": text, "wall_s": wall})
    finally:
        os.chdir(here)
    _save("example", printed)


def rig(n: float) -> cal.Rig:
    return cal.Rig({**TRUTH, "n": n}, commands={"duty": DUTY}, rtol=TRUTH_RTOL)


def truth_traces(again: bool) -> None:
    """The truth's noise-free trace at each frequency (pam.fmu through fmpy), and the
    training trace as the rig's sensor gives it."""
    for n in FREQUENCIES:
        path = OUT / f"truth_{n:g}Hz.csv"
        if path.exists() and not again:
            continue
        began = time.perf_counter()
        write_columns(path, cal.clean(rig(n)), fmt="%.17g")
        _save(f"truth_{n:g}Hz_s", time.perf_counter() - began)
    clean = _read(OUT / f"truth_{TRAIN:g}Hz.csv")
    write_columns(OUT / "train.csv", cal.measured(rig(TRAIN), SEED, clean), fmt="%.12g")


def _read(path: Path) -> dict[str, np.ndarray]:
    table = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.asarray(table[name]) for name in table.dtype.names}


def _plant(name: str, n: float, trace: cal.Trace) -> cal.OpenLoop:
    model = COARSE[name]
    return cal.OpenLoop({**model["base"], "n": n}, cal.changes(trace.time, trace.inputs),
                        rtol=model["rtol"])


def fits(again: bool) -> None:
    """Each coarse model fitted to the training trace, as `pam fit` fits it."""
    trace = cal.read_trace(OUT / "train.csv")
    for name, model in COARSE.items():
        path = OUT / f"fit_{name}.json"
        if path.exists() and not again:
            continue
        plant = _plant(name, TRAIN, trace)
        free = cal.resolve(model["free"], (plant.start, plant.limits), ("p2",))
        began = time.perf_counter()
        result = cal.fit(plant, trace, free, cal.Settings(diff_step=model["diff_step"]))
        entry = cal.record(result, loop=False, base={**model["base"], "n": TRAIN},
                           data="train.csv", window=None, rtol=model["rtol"])
        entry["wall_s"] = time.perf_counter() - began
        cal.write_json(path, entry)
        print(cal.table(result), flush=True)


def predictions() -> None:
    """Each fitted model driven by the same commands at every frequency, against the
    truth as its sensor would show it without noise (the truth plus the rig's offset)."""
    columns: dict[str, np.ndarray] = {}
    for n in FREQUENCIES:
        truth = _read(OUT / f"truth_{n:g}Hz.csv")
        trace = cal.make_trace(truth)
        columns |= {"time": truth["time"], f"truth_{n:g}Hz": truth["p2"] + cal.OFFSET["p2"]}
        for name in COARSE:
            estimates = json.loads((OUT / f"fit_{name}.json").read_text())["estimates"]
            model = {k: v for k, v in estimates.items() if "." not in k}
            p2 = _plant(name, n, trace).simulate(model, trace.time)["p2"]
            columns[f"{name}_{n:g}Hz"] = p2 + estimates["p2.offset"]
    write_columns(OUT / "predictions.csv", columns, fmt="%.12g")


def _scan(key: str, base: Mapping[str, float], sides: tuple, where: Executor,
          resume: bool) -> None:
    path = OUT / f"scan_{key}.csv"
    values = [float(v) for v in np.linspace(5.0, 200.0, POINTS)]
    pairs = scan_pairs(dict(base), "n", values, sides)
    points, wall = compare_resumable(path.with_suffix(".partial.pkl"), pairs,
                                     settings_for("periodic"), where, resume, CHUNK,
                                     f"scan {key}", along="n")
    result = ScanResult("n", np.asarray(values), points)
    columns = {**result.columns(), "regime1": np.array([p.a.regime for p in points]),
               "regime2": np.array([p.b.regime for p in points])}
    write_columns(path, columns, fmt="%.17g")
    path.with_suffix(".partial.pkl").unlink()
    _save(f"scan_{key}_s", wall)
    print(f"scan {key}: {wall:.0f} s, bands {result.bands()}", flush=True)


def scans(where: Executor, again: bool) -> None:
    """The band scans: the truth (Model 1 against Model 2 with every option, N = 64),
    and each coarse model fitted and at its datasheet values (the FMU's defaults)."""
    todo = [("truth", TRUTH, ({"model": 1}, {"model": 2, "N_0": 1}))]
    for name, model in COARSE.items():
        estimates = json.loads((OUT / f"fit_{name}.json").read_text())["estimates"]
        fitted = {k: v for k, v in estimates.items() if "." not in k}
        sides = ({"model": 1}, model["side2"])
        todo += [(name, {**model["base"], **fitted}, sides),
                 (f"{name}-datasheet", dict(model["base"]), sides)]
    for key, base, sides in todo:
        if not (OUT / f"scan_{key}.csv").exists() or again:
            params.preflight({**base, **sides[0]})
            _scan(key, base, sides, where, resume=True)


def run(workers: int, again: set[str]) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    where = Executor(workers)
    if "example" in again or "example" not in _results():
        example()
    truth_traces("truth" in again)
    fits("fits" in again)
    predictions()
    scans(where, "scans" in again)
    _save("made", {
        "when": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, load "
                   f"{os.getloadavg()[0]:.1f}", "workers": workers})
