"""The periodic page's measurements: the scans of docs/reproduction.md made again with
the periodic regime (Newton shooting), by `pam scan` / `pam map --regime periodic` into
docs/figures/scan-periodic/, scan-sine-periodic/, scan-sine-fig6-periodic/ and
map-periodic/ (CSVs with the residuals and multipliers), and their agreement with runs
simulated to 10 s, into docs/figures/periodic/ (agreement.csv, results.json). A few
minutes on two cores.
"""

from __future__ import annotations

import datetime
import json
import os
import platform
import time

import numpy as np

from pam.criteria import Comparison
from pam.engine import Executor
from pam.model import PAPER_CASES
from pam.regime import LONG, Settings, long_comparisons
from pam.studies import compare_many, model_pair, scan_pairs, write_columns
from tools.docs.commands import cli
from tools.docs.periodic.settings import (
    EARLY,
    FIGURES,
    N_VALUES,
    OUT,
    PAIRED,
    RESULTS,
    SCANS,
)


def _columns(study: str, xs: list[float], shot: list[Comparison], long: list[Comparison],
             sim: list[Comparison]) -> dict[str, list]:
    def rel(a: float, b: float) -> float:
        return a / b - 1 if b else float("nan")

    cols: dict[str, list] = {"study": [study] * len(xs), "n": list(xs)}
    for side, get in (("1", lambda c: c.a), ("2", lambda c: c.b)):
        cols[f"A{side}_periodic_Pa"] = [get(c).amplitude for c in shot]
        cols[f"A{side}_long_Pa"] = [get(c).amplitude for c in long]
        cols[f"A{side}_simulate_Pa"] = [get(c).amplitude for c in sim]
        cols[f"error{side}_periodic"] = [rel(get(s).amplitude, get(g).amplitude)
                                         for s, g in zip(shot, long, strict=True)]
        cols[f"error{side}_simulate"] = [rel(get(s).amplitude, get(g).amplitude)
                                         for s, g in zip(sim, long, strict=True)]
        cols[f"long_change{side}"] = [get(g).residual for g in long]
        cols[f"residual{side}"] = [get(c).residual for c in shot]
        cols[f"multiplier{side}"] = [get(c).multiplier for c in shot]
    for name, group in (("periodic", shot), ("long", long), ("simulate", sim)):
        cols[f"undesirable_{name}"] = [c.undesirable() for c in group]
    return cols


def agreement(where: Executor) -> tuple[dict[str, list], dict[str, object]]:
    """Shooting, the simulated rule and 10 s runs on the full scans and the cases."""
    table: dict[str, list] = {}
    summary: dict[str, object] = {}
    studies = {"square": (SCANS["scan-periodic"][1], SCANS["scan-periodic"][2]),
               "sine": (SCANS["scan-sine-periodic"][1], SCANS["scan-sine-periodic"][2])}
    jobs = [(name, scan_pairs(base, "n", N_VALUES), rtol, N_VALUES, "n")
            for name, (base, rtol) in studies.items()]
    cases = sorted(PAPER_CASES)
    jobs.append(("cases", [model_pair(PAPER_CASES[c]) for c in cases], 1e-6,
                 [PAPER_CASES[c].get("n", 40.0) for c in cases], None))
    for name, pairs, rtol, xs, along in jobs:
        began = time.perf_counter()
        shot = compare_many(pairs, Settings(regime="periodic", rtol=rtol), where, along=along)
        t_shot = time.perf_counter() - began
        began = time.perf_counter()
        sim = compare_many(pairs, Settings(rtol=rtol), where)
        t_sim = time.perf_counter() - began
        long = long_comparisons(pairs, Settings(rtol=rtol), where)
        cols = _columns(name if along else "case", xs, shot, long, sim)
        if not along:
            cols["study"] = cases
        for key, values in cols.items():
            table.setdefault(key, []).extend(values)
        errors = {kind: float(np.nanmax(np.abs(cols[f"error1_{kind}"] + cols[f"error2_{kind}"])))
                  for kind in ("periodic", "simulate")}
        # where the 10 s run does not repeat itself to 0.5 % (Model 1's few pascals at
        # high frequency, the integrator's noise), it is no yardstick to 0.5 %: there
        # the error is compared with that run's own change from one period to the next
        settled, noisy = {}, {}
        for kind in ("periodic", "simulate"):
            err = np.abs(np.array(cols[f"error1_{kind}"] + cols[f"error2_{kind}"]))
            change = np.array(cols["long_change1"] + cols["long_change2"])
            calm = change <= 0.005
            settled[kind] = 100 * float(err[calm].max())
            noisy[kind] = float((err[~calm] / change[~calm]).max()) if (~calm).any() else 0.0
        summary[name] = {
            "rtol": rtol, "points": len(xs), "wall_periodic_s": t_shot, "wall_simulate_s": t_sim,
            "max_error_percent": {k: 100 * v for k, v in errors.items()},
            "max_error_percent_settled": settled, "error_over_own_change": noisy,
            "unsettled_runs": int(sum(c > 0.005 for c in cols["long_change1"]
                                      + cols["long_change2"])),
            "verdicts_differ": {k: [x for x, a, b in zip(xs, cols[f"undesirable_{k}"],
                                                        cols["undesirable_long"], strict=True)
                                    if a != b] for k in ("periodic", "simulate")},
            "long_unsettled": [x for x, c1, c2 in zip(xs, cols["long_change1"],
                                                       cols["long_change2"], strict=True)
                               if max(c1, c2) > 0.005],
            "max_multiplier": float(max(cols["multiplier1"] + cols["multiplier2"])),
            "max_residual": float(max(cols["residual1"] + cols["residual2"])),
            "flagged_periodic": [x for x, c in zip(xs, shot, strict=True) if c.flags],
        }
        print(f"{name}: {json.dumps(summary[name]['max_error_percent'])}", flush=True)
    return table, summary


def against_simulated() -> dict[str, dict[str, object]]:
    """Each periodic scan against the simulated one of docs/reproduction.md beside it
    (the same parameters and tolerances): amplitudes, verdicts, flags; and where they
    differ by more than the rule's 0.5 %, a 10 s run says which is right."""
    from pam.regime import last_period

    out = {}
    for mine, theirs in PAIRED.items():
        name = "map.csv" if mine.startswith("map") else "scan.csv"
        base, rtol = (SCANS[mine][1], SCANS[mine][2]) if mine in SCANS else ({}, 1e-6)
        a = np.genfromtxt(FIGURES / mine / name, delimiter=",", names=True, dtype=None,
                          encoding="utf-8")
        b = np.genfromtxt(FIGURES / theirs / name, delimiter=",", names=True)
        both = (a["periodic1"] == 1) & (a["periodic2"] == 1) & (b["periodic1"] == 1) & (
            b["periodic2"] == 1)
        ratio = np.abs(np.stack([a["A1_Pa"] / b["A1_Pa"], a["A2_Pa"] / b["A2_Pa"]]) - 1)
        disputed = []
        for side, i in zip(*np.nonzero((ratio > 0.005) & both), strict=True):
            config = {**base, "n": float(a["n"][i]), "model": float(side + 1)}
            if "L0" in a.dtype.names:
                config["L0"] = float(a["L0"][i])
            long = last_period(config, Settings(rtol=rtol)).amplitude
            disputed.append({"config": config, "long": long,
                             "periodic_error": float(a[f"A{side + 1}_Pa"][i] / long - 1),
                             "simulate_error": float(b[f"A{side + 1}_Pa"][i] / long - 1)})
        out[mine] = {"points": int(a.size), "both_periodic": int(both.sum()),
                     "max_difference_percent": 100 * float(ratio[:, both].max()),
                     "verdicts_differ": int((a["undesirable"] != b["undesirable"]).sum()),
                     "not_periodic_simulated": int(((b["periodic1"] == 0)
                                                    | (b["periodic2"] == 0)).sum()),
                     "not_periodic_shooting": int(((a["periodic1"] == 0)
                                                   | (a["periodic2"] == 0)).sum()),
                     "disputed": disputed}
    return out


def early_stops() -> dict[str, dict[str, float]]:
    """The simulated rule, shooting and a 10 s run where the rule stops too early."""
    from pam.regime import find, last_period

    out = {}
    for name, config in EARLY.items():
        sim, shot = find(config, Settings()), find(config, Settings(regime="periodic"))
        long = last_period(config, Settings())
        out[name] = {"simulate": sim.amplitude, "simulate_at_s": sim.time,
                     "simulate_periods": sim.periods, "simulate_mean": sim.mean,
                     "periodic": shot.amplitude, "periodic_mean": shot.mean,
                     "periodic_periods": shot.periods, "long": long.amplitude,
                     "long_mean": long.mean, "multiplier": shot.multiplier}
    return out


def run(workers: int) -> None:
    """The scans by `pam`, the agreement, the early stops and the pairs, into the
    folders of docs/figures/ and results.json."""
    OUT.mkdir(parents=True, exist_ok=True)
    where = Executor(workers, progress=False)
    printed = {}
    for folder, (extra, _, _) in SCANS.items():
        printed[folder] = cli(["scan", "--regime", "periodic", "--workers", str(workers),
                               "--no-progress", *extra, "--out", str(FIGURES / folder)])
    printed["map-periodic"] = cli(["map", "--regime", "periodic", "--x", "n:5:200:40",
                                   "--y", "L0:0.5:3:11", "--workers", str(workers),
                                   "--no-progress", "--out", str(FIGURES / "map-periodic")])
    table, summary = agreement(where)
    write_columns(OUT / "agreement.csv", table, fmt="%.10g")
    RESULTS.write_text(json.dumps({
        "made": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, load "
                   f"{os.getloadavg()[0]:.1f}", "workers": workers, "long_s": LONG,
        "printed": {k: v[0] for k, v in printed.items()},
        "wall_s": {k: v[1] for k, v in printed.items()},
        "agreement": summary, "early_stops": early_stops(),
        "against_simulated": against_simulated()}, indent=1))


def paired_only() -> None:
    """The last step again, on the scans already written."""
    results = json.loads(RESULTS.read_text())
    results["against_simulated"] = against_simulated()
    RESULTS.write_text(json.dumps(results, indent=1))
