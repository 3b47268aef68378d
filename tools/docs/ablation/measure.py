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
import pickle
import time
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from pam.criteria import Comparison, Periodic, RepeatRule
from pam.engine import Executor, core, map_ordered, params
from pam.model import PAPER_CASES
from pam.orbits import Options
from pam.regime import LongJob, Settings, run_long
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
    COLD_START,
    LEVELS,
    RESIDUAL_GATE,
    SEGMENTS,
    SWITCHING,
    WAVEFORMS,
    fallback_seconds,
    iso_conductance,
    levels_for,
)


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


def _measured(partial: Path, pairs: list, settings: Settings, where: Executor,
              resume: bool, chunk: int, desc: str, along: str | None = None
              ) -> tuple[list[Comparison], float]:
    """Every pair compared, `chunk` pairs at a time; the chunks done are kept in the
    pickle `partial` until all are, so that with `resume` an interrupted run of the same
    pairs and settings goes on from its last whole chunk (the full-option runs take
    hours). The comparisons and the wall time they took."""
    done: dict = pickle.loads(partial.read_bytes()) if resume and partial.exists() else {}
    if done.get("pairs") != pairs or done.get("settings") != settings:
        done = {"pairs": pairs, "settings": settings, "points": [], "wall_s": 0.0}
    while len(done["points"]) < len(pairs):
        began = time.perf_counter()
        part = pairs[len(done["points"]):len(done["points"]) + chunk]
        found = compare_many(part, settings, where,
                             f"{desc} from pair {len(done['points'])}", along=along)
        done["points"] += _long_where_no_orbit(part, found, settings, where)
        done["wall_s"] += time.perf_counter() - began
        partial.write_bytes(pickle.dumps(done))
    return done["points"], done["wall_s"]


def run_scan(out: Path, waveform: str, name: str, values: list[float],
             where: Executor, settings: Settings, resume: bool, chunk: int = 50) -> None:
    """The scan of one level, 50 points (two chains per worker) at a time."""
    path = out / f"scan_{waveform}_{name}.csv"
    partial = path.with_suffix(".partial.pkl")
    base = {"waveform": WAVEFORMS[waveform]}
    common, sides = level(name, base)
    pairs = scan_pairs({**base, **common}, "n", values, sides)
    points, wall = _measured(partial, pairs, settings, where, resume, chunk,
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


def _long_where_no_orbit(pairs: list, found: list[Comparison], settings: Settings,
                         where: Executor) -> list[Comparison]:
    """The periodic regime's points where shooting found no stable orbit, or one whose
    residual is above RESIDUAL_GATE, simulated for fallback_seconds instead (their regime
    column says so): with the wall memories the slowest multipliers reach 0.98 per
    period, and the map is too far from linear for Anderson at some frequencies; a long
    run settles where shooting does not."""
    jobs = {(i, k): LongJob(dict(pairs[i][k]), settings, fallback_seconds(pairs[i]))
            for i, c in enumerate(found) for k, side in enumerate((c.a, c.b))
            if _no_orbit(side)}
    # only the sides without an orbit, the longest runs first so that none is left last
    order = sorted(jobs, key=lambda key: -jobs[key].end)
    again = dict(zip(order, map_ordered(run_long, [jobs[key] for key in order], where,
                                        "long runs where shooting found no orbit"),
                     strict=True))
    return [Comparison(again.get((i, 0), c.a), again.get((i, 1), c.b), c.near_zero)
            for i, c in enumerate(found)]


def settings_for(regime: str) -> Settings:
    """The runs' settings. Shooting here starts cold from a second simulated (the map's
    section begins there) instead of from 3 periods, and does not search for
    subharmonics: measured at level (c), 96-102 Hz, Model 1, a chain started so
    converged at all 7 points in 79 s, within 0.2 % of 4 s runs, where from 3 periods
    every point failed, and each failure's subharmonic and cold retries cost minutes
    before the 4 s run that decides anyway (the wall's heat memory relaxes in 0.2 to
    1 s, the cold start's 3 periods leave it far from its orbit)."""
    if regime != "periodic":
        return Settings(regime=regime)
    return Settings(regime=regime, rule=RepeatRule(min_time=COLD_START),
                    shooting=Options(subharmonics=1))


def _no_orbit(side: Periodic) -> bool:
    """A side that shooting did not settle as a stable orbit of the PWM period within
    RESIDUAL_GATE: the long run decides it."""
    return side.regime == "periodic" and (not side.periodic
                                          or side.residual > RESIDUAL_GATE)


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
    points, wall = _measured(path.with_suffix(".partial.pkl"), pairs, settings, where,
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
    points = _long_where_no_orbit(pairs, compare_many(pairs, settings, where, "convergence"),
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
