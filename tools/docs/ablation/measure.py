"""The ablation's measurements, each written to docs/figures/ablation/ as soon as it is
made (one CSV per scan and fidelity level, cases_*.csv, runs.json with the wall times),
so that an interrupted run resumes: what each new piece of physics changes in the
amplitude of p2 and in the undesirable PWM frequencies (Model 1 against Model 2, as
`pam scan` decides them), for the paper's cases and for a scan of n at the Fig. 4b
geometry (the defaults), by model fidelity:

  (a) the paper's one-cell models (N_L = N_0 = 1);
  (b) converged lines with the paper's laws (N_L = N_0 = 32; Model 2 N_L = 32);
  (c) (b) with unsteady friction and wall heat (friction 3, capacitance 3);
  (d) (c) with choked ISO 6358 orifices, b = 0.3, C converted from (d, zeta);
  (e) (d) with a 2 ms valve (t_open = t_close = 2 ms).

Not run in CI: the full-option scans take from tens of minutes (sine) to hours (square)
on two cores.
"""

from __future__ import annotations

import datetime
import json
import math
import time
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from pam.engine import Executor, core, params
from pam.model import PAPER_CASES
from pam.regime import Settings
from pam.studies import (
    ScanResult,
    Sides,
    compare_many,
    model_pair,
    scan_pairs,
    write_columns,
)
from tools.docs.ablation.settings import (
    B_VALVE,
    CASES,
    LEVELS,
    SEGMENTS,
    SWITCHING,
    WAVEFORMS,
    iso_conductance,
    levels_for,
)
from tools.docs.regime_runs import compare_resumable, long_where_no_orbit, settings_for


def level(name: str, base: Mapping[str, float]) -> tuple[dict[str, float], Sides]:
    """The common overrides of fidelity level `name` on `base`, and its two sides."""
    if name == "a":
        return {}, ({"model": 1}, {"model": 2})
    common: dict[str, float] = {}
    if name in "cde":
        common |= {"friction": 3, "capacitance": 3}
    if name in "de":
        v = params.full(base)
        common |= {"orifice_S": 2, "orifice_1": 2, "b_S": B_VALVE, "b_1": B_VALVE,
                   "C_S": iso_conductance(v["d"], v["zeta"], v["R"]),
                   "C_1": iso_conductance(v["d1"], v["zeta1"], v["R"])}
    if name == "e":
        common |= {"t_open": SWITCHING, "t_close": SWITCHING}
    return common, ({"model": 1, "N_L": SEGMENTS, "N_0": SEGMENTS},
                    {"model": 2, "N_L": SEGMENTS})


def _record(out: Path, key: str, entry: dict) -> None:
    path = out / "runs.json"
    runs = json.loads(path.read_text()) if path.exists() else {}
    runs[key] = entry | {"when": datetime.datetime.now(datetime.timezone.utc).isoformat(
        timespec="seconds")}
    path.write_text(json.dumps(runs, indent=1))


def _cost(columns: Mapping[str, np.ndarray], wall: float, workers: int) -> dict:
    simulated = float(np.sum(columns["settled1_s"]) + np.sum(columns["settled2_s"]))
    return {"wall_s": wall, "workers": workers, "simulated_s": simulated,
            "cpu_s_per_simulated_s": wall * workers / simulated if simulated else math.nan}


def run_scan(out: Path, waveform: str, name: str, values: list[float],
             where: Executor, settings: Settings, resume: bool, chunk: int = 50) -> None:
    """The scan of one level, 50 points (two chains per worker) at a time."""
    path = out / f"scan_{waveform}_{name}.csv"
    partial = path.with_suffix(".partial.pkl")
    base = {"waveform": WAVEFORMS[waveform]}
    common, sides = level(name, base)
    pairs = scan_pairs({**base, **common}, "n", values, sides)
    points, wall = compare_resumable(partial, pairs, settings, where, resume, chunk,
                             f"scan {waveform} {name}", along="n")
    result = ScanResult("n", np.asarray(values), points)
    # the regime of each side: where shooting found no orbit a side was simulated
    columns = {**result.columns(), "regime1": np.array([p.a.regime for p in points]),
               "regime2": np.array([p.b.regime for p in points])}
    write_columns(path, columns, fmt="%.17g")
    _record(out, f"scan {waveform} {name}", {**_cost(columns, wall, where.workers),
                                        "bands": result.bands(), "overrides": common})
    partial.unlink()
    print(f"scan {waveform} {name}: {wall:.0f} s, bands {result.bands()}", flush=True)


def run_cases(out: Path, waveform: str, where: Executor, settings: Settings,
              resume: bool) -> None:
    """Every paper case (its geometry; the sine of the paper, or the square PWM at the
    default duty) at every level, a case at a time."""
    keys, pairs = [], []
    for case in CASES:
        base = {**PAPER_CASES[case], "waveform": WAVEFORMS[waveform]}
        for name in levels_for(waveform):
            common, sides = level(name, base)
            keys.append((case, name))
            pairs.append(model_pair({**base, **common}, sides))
    path = out / f"cases_{waveform}.csv"
    points, wall = compare_resumable(path.with_suffix(".partial.pkl"), pairs, settings, where,
                             resume, len(levels_for(waveform)), f"cases {waveform}")
    columns = {"case": [CASES.index(c) for c, _ in keys],
               "level": [LEVELS.index(n) for _, n in keys],
               "A1_Pa": [p.a.amplitude for p in points],
               "A2_Pa": [p.b.amplitude for p in points],
               "divergence_percent": [p.divergence for p in points],
               "periodic1": [p.a.periodic for p in points],
               "periodic2": [p.b.periodic for p in points],
               "settled1_s": [p.a.time for p in points],
               "settled2_s": [p.b.time for p in points],
               "regime1": np.array([p.a.regime for p in points]),
               "regime2": np.array([p.b.regime for p in points])}
    write_columns(path, columns, fmt="%.17g")
    _record(out, f"cases {waveform}", {**_cost(columns, wall, where.workers), "cases": CASES,
                                  "levels": list(levels_for(waveform))})
    path.with_suffix(".partial.pkl").unlink()
    print(f"cases {waveform}: {wall:.0f} s", flush=True)


def orifice_flows(out: Path, p_up: float = 5e5, points: int = 197) -> None:
    """The supply orifice's mass flow at the default orifice, measured through the core
    (its G_S output at t = 0, waveform 3: pS = p_supply against p12 = p_init) at
    downstream/upstream pressure ratios r, both ways: forward from the valve at p_up,
    reverse towards it from the pipeline at p_up."""
    ratios = np.linspace(0.02, 1.0, points)
    laws = {"paper": {}, "iso_b0": {"orifice_S": 2},
            "iso_b03": {"orifice_S": 2, "b_S": B_VALVE}}

    def flow(up: float, down: float, law: Mapping[str, float]) -> float:
        result, _ = core.simulate({"waveform": 3, "p_supply": up, "p_init": down, **law},
                                  np.zeros(1))
        return float(result["G_S"][0])

    columns: dict[str, list[float]] = {"ratio": list(ratios)}
    for name, law in laws.items():
        columns[f"{name}_forward_kg_s"] = [flow(p_up, r * p_up, law) for r in ratios]
        columns[f"{name}_reverse_kg_s"] = [-flow(r * p_up, p_up, law) for r in ratios]
    write_columns(out / "orifice_laws.csv", columns, fmt="%.17g")


def reynolds(out: Path, seconds: float = 1.0) -> None:
    """How turbulent the Fig. 4b system runs: at each level, Model 1 simulated for
    `seconds` under the sine at 40 Hz; over its last PWM period, the largest |v| of the
    pipeline's first segment (beside the valve) and p12's mean give Re = rho |v| D_L/mu
    and the Stokes-layer Reynolds number U sqrt(2 nu/omega)/nu."""
    rows: dict[str, list[float]] = {"level": [], "v_max_m_s": [], "p12_mean_Pa": [],
                                    "reynolds": [], "stokes_reynolds": []}
    base = {"waveform": WAVEFORMS["sine"]}
    for name in LEVELS[:-1]:
        common, (side, _) = level(name, base)
        values = params.full({**base, **common, **side})
        n = values["n"]
        t = np.linspace(0.0, seconds, int(round(seconds * n * 64)) + 1)
        result, _ = core.simulate(values, t)
        last = t >= seconds - 1.0 / n - 1e-12
        v_max = float(np.abs(result["v"][last]).max())
        p_mean = float(result["p12"][last].mean())
        nu = values["mu"] * values["R"] * values["T_S"] / p_mean
        for key, value in (("level", LEVELS.index(name)), ("v_max_m_s", v_max),
                           ("p12_mean_Pa", p_mean), ("reynolds", v_max * values["D_L"] / nu),
                           ("stokes_reynolds",
                            v_max * math.sqrt(2.0 / (2 * math.pi * n * nu)))):
            rows[key].append(value)
    write_columns(out / "reynolds.csv", rows, fmt="%.10g")


def convergence(out: Path, where: Executor, settings: Settings) -> None:
    """The fullest level of each waveform at the Fig. 4b case with N = 32 and 64: how far
    the segment count of every other run is from converged, with the new physics."""
    keys, pairs = [], []
    for waveform in WAVEFORMS:
        base = {"waveform": WAVEFORMS[waveform]}
        name = levels_for(waveform)[-1]
        common, (a, b) = level(name, base)
        for n in (SEGMENTS, 2 * SEGMENTS):
            keys.append((waveform, name, n))
            pairs.append(model_pair({**base, **common}, ({**a, "N_L": n, "N_0": n},
                                                         {**b, "N_L": n})))
    began = time.perf_counter()
    points = long_where_no_orbit(pairs, compare_many(pairs, settings, where, "convergence"),
                                  settings, where)
    write_columns(out / "convergence.csv", {
        "waveform": [WAVEFORMS[w] for w, _, _ in keys],
        "level": [LEVELS.index(name) for _, name, _ in keys], "N": [n for _, _, n in keys],
        "A1_Pa": [p.a.amplitude for p in points], "A2_Pa": [p.b.amplitude for p in points],
        "divergence_percent": [p.divergence for p in points]}, fmt="%.17g")
    _record(out, "convergence", {"wall_s": time.perf_counter() - began})


def run(out: Path, workers: int, waveforms: list[str], points: int, levels: list[str],
        regime: str, resume: bool) -> None:
    """Every measurement of the section into `out`; with `resume`, those whose files are
    written already are kept (the scans and cases resume from their last whole chunk)."""
    orifice_flows(out)
    if not (resume and (out / "reynolds.csv").exists()):
        reynolds(out)
    where = Executor(workers)
    values = [float(v) for v in np.linspace(5.0, 200.0, points)]
    for waveform in waveforms:
        if not (resume and (out / f"cases_{waveform}.csv").exists()):
            run_cases(out, waveform, where, settings_for(regime), resume)
        for name in levels_for(waveform):
            if name in levels and not (
                    resume and (out / f"scan_{waveform}_{name}.csv").exists()):
                run_scan(out, waveform, name, values, where, settings_for(regime), resume)
    if not (resume and (out / "convergence.csv").exists()):
        convergence(out, where, settings_for(regime))
