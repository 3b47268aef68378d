"""The validation's measurements: every number of docs/validation.md, sections 1-9, into
docs/figures/validation/results.json (a step at a time, so that a run resumes), and the
CSVs of the figures and the two profile figures (drawn from runs) beside it. A few
minutes on two cores.
"""

from __future__ import annotations

import datetime
import json
import math
import os
import platform
import subprocess
import sys
import time

import numpy as np

from pam.acoustics import line_modes as M
from pam.criteria import Comparison
from pam.engine import Executor, core, core_library, map_ordered, params
from pam.model import PAPER_CASES
from pam.regime import Job, Settings, timed_job
from pam.studies import MapResult, compare_many, profile, write_columns
from pam.studies import validation as V
from tools import REPO
from tools.docs.validation.settings import (
    CASES,
    CI_RULE,
    CONVERGED,
    DOC_RULE,
    MAP_L0,
    MAP_N,
    N_EXTRA,
    N_LIST,
    OUT,
    RESULTS,
    SCAN_N,
    TEST_FILES,
)


def configs(case: str) -> dict[str, dict[str, float]]:
    """The four series of the convergence table; N is applied by V.segmented."""
    base = PAPER_CASES[case]
    return {"M1 iso": {**base, "model": 1, "capacitance": 1},
            "M1 adi": {**base, "model": 1, "capacitance": 2},
            "M2 iso": {**base, "model": 2, "capacitance": 1},
            "M2 adi": {**base, "model": 2, "capacitance": 2}}


# ---- measurements ------------------------------------------------------------------

def wall_times() -> dict[str, float]:
    """Seconds for fig4b, 0.5 s simulated on a 1 ms grid (each point a solver stop),
    best of three."""
    t = np.linspace(0.0, 0.5, 501)
    out = {}
    for label, extra in [("M1 N=1", {}), ("M1 N=8", {"N_L": 8, "N_0": 8}),
                         ("M1 N=16", {"N_L": 16, "N_0": 16}),
                         ("M1 N=32", {"N_L": 32, "N_0": 32}),
                         ("M1 N=64", {"N_L": 64, "N_0": 64}),
                         ("M1 N=128", {"N_L": 128, "N_0": 128}),
                         ("M2 N_L=1", {"model": 2}), ("M2 N_L=32", {"model": 2, "N_L": 32})]:
        best = math.inf
        for _ in range(3):
            began = time.perf_counter()
            core.simulate({**PAPER_CASES["fig4b"], **extra}, t)
            best = min(best, time.perf_counter() - began)
        out[label] = best
    return out


def resonance_table() -> list[dict[str, float]]:
    rows = []
    for line in V.LINES:
        for cap in (V.ISOTHERMAL, V.ADIABATIC):
            for n in N_LIST:
                values = V.lossless_line(line, n, cap)
                a, lx = M.wave_speed(params.full(values)), V.line_length(values, line)
                f = V.resonances(values, 2)
                rows.append({"line": line, "capacitance": cap, "N": n, "a": a, "Lx": lx,
                             "f1": float(f[0]), "f2": float(f[1]) if n > 1 else math.nan,
                             "exact1": M.quarter_wave(1, a, lx),
                             "exact2": M.quarter_wave(2, a, lx), "one_cell": M.one_cell(a, lx)})
    return rows


def front_table() -> list[dict[str, float]]:
    rows, curves = [], {}
    for n in (1, 8, 16, 32, 64):
        for line in V.LINES:
            r = V.step_response(line, n)
            rows.append({"line": line, "N": n,
                         "max_before": float(np.abs(r.rise[r.tau < 0.85]).max()),
                         "at_1_1": float(r.rise[r.tau <= 1.1][-1])})
            if line == "pipeline":
                curves[f"rise_N{n}"] = r.rise
                curves["tau"] = r.tau
    write_columns(OUT / "front.csv", curves)
    return rows


def rest_modes() -> dict[str, list[float]]:
    """Modes of the default system (Fig. 4b geometry) at rest at 0.3 MPa."""
    out = {}
    for label, extra in [("M1 N=1", {}), ("M1 N=32", {"N_L": 32, "N_0": 32}),
                         ("M2 N_L=1", {"model": 2}), ("M2 N_L=32", {"model": 2, "N_L": 32})]:
        f, zeta = V.modes(V.at_rest({**PAPER_CASES["fig4b"], **extra}, 3e5), 4, 0.2)
        out[label] = [float(x) for x in f]
        out[label + " damping"] = [float(x) for x in zeta]
    return out


def convergence(workers: int) -> dict[str, dict[str, list[float]]]:
    jobs, keys = [], []
    for case in CASES:
        for series, values in configs(case).items():
            n_list = N_LIST + ([N_EXTRA] if series == "M1 iso" else [])
            for n in n_list:
                jobs.append(Job(V.segmented(values, n), Settings(rule=DOC_RULE)))
                keys.append((case, series, n, "doc"))
        for n in (32, 64):  # the CI test's rule, for comparison
            jobs.append(Job(V.segmented(configs(case)["M1 iso"], n), Settings(rule=CI_RULE)))
            keys.append((case, "M1 iso", n, "ci"))
    print(f"convergence: {len(jobs)} runs", flush=True)
    done = map_ordered(timed_job, jobs, Executor(workers), "convergence")
    out: dict[str, dict[str, list[float]]] = {}
    for (case, series, n, rule), (result, wall) in zip(keys, done, strict=True):
        entry = out.setdefault(case, {}).setdefault(f"{series} {rule}", {
            "N": [], "amplitude": [], "periodic": [], "settled": [], "wall": []})
        for name, value in (("N", n), ("amplitude", result.amplitude),
                            ("periodic", result.periodic), ("settled", result.time),
                            ("wall", wall)):
            entry[name].append(value)
    return out


def _compare(pairs: list[tuple[dict, dict]], workers: int, desc: str) -> list[Comparison]:
    """The scan machinery with the default rule, that of every subcommand."""
    return compare_many(pairs, Settings(), Executor(workers), desc)


SIDES = {"paper": ({"model": 1}, {"model": 2}),
         "converged": ({"model": 1, "N_L": CONVERGED, "N_0": CONVERGED},
                       {"model": 2, "N_L": CONVERGED}),
         "converged vs paper M2": ({"model": 1, "N_L": CONVERGED, "N_0": CONVERGED},
                                   {"model": 2})}


def divergence_maps(workers: int) -> dict[str, dict]:
    """(A1 - A2)/A2 over (n, L0), default pipeline, sine valve pressure (eq. 30)."""
    base = {"waveform": 2}
    out = {}
    for name, (a, b) in SIDES.items():
        pairs = [({**base, **a, "n": n, "L0": l0}, {**base, **b, "n": n, "L0": l0})
                 for l0 in MAP_L0 for n in MAP_N]
        points = _compare(pairs, workers, f"map {name}")
        result = MapResult("n", np.array(MAP_N), "L0", np.array(MAP_L0), points)
        write_columns(OUT / f"map_{name.replace(' ', '_')}.csv", result.columns(),
                      fmt="%.17g")
        out[name] = {"divergence": result.divergence().tolist(),
                     "flagged": result.flagged().tolist(),
                     "A1": [p.a.amplitude for p in points], "A2": [p.b.amplitude for p in points]}
    return out


def frequency_scan(workers: int) -> dict[str, list[float]]:
    """Amplitude against n for the Fig. 4b geometry: where the resonances sit."""
    labels = {"M1 N=1": {"model": 1}, f"M1 N={CONVERGED}": SIDES["converged"][0],
              "M2 N_L=1": {"model": 2}, f"M2 N_L={CONVERGED}": SIDES["converged"][1]}
    out: dict[str, list[float]] = {"n": SCAN_N}
    pairs = [({**PAPER_CASES["fig4b"], **labels["M1 N=1"], "n": n},
              {**PAPER_CASES["fig4b"], **labels[f"M1 N={CONVERGED}"], "n": n}) for n in SCAN_N]
    pairs += [({**PAPER_CASES["fig4b"], **labels["M2 N_L=1"], "n": n},
               {**PAPER_CASES["fig4b"], **labels[f"M2 N_L={CONVERGED}"], "n": n})
              for n in SCAN_N]
    points = _compare(pairs, workers, "frequency scan")
    k = len(SCAN_N)
    out["M1 N=1"] = [p.a.amplitude for p in points[:k]]
    out[f"M1 N={CONVERGED}"] = [p.b.amplitude for p in points[:k]]
    out["M2 N_L=1"] = [p.a.amplitude for p in points[k:]]
    out[f"M2 N_L={CONVERGED}"] = [p.b.amplitude for p in points[k:]]
    write_columns(OUT / "frequency_scan.csv", out, fmt="%.17g")
    return out


def profiles() -> None:
    """The start-up under the default square PWM, and Fig. 4b's periodic regime."""
    for name, values, start, title in [
            ("profile_square", {"N_L": 32, "N_0": 32}, 0.0,
             "default parameters (square PWM 40 Hz, duty 0.5), N_L = N_0 = 32"),
            ("profile_fig4b", {**PAPER_CASES["fig4b"], "N_L": 32, "N_0": 32}, 0.45,
             "fig4b (sine valve pressure), N_L = N_0 = 32, periodic regime")]:
        prof = profile.space_time(values, start + 0.05, 1e-4, start=start)
        profile.plot(prof, OUT / f"{name}.png", title=title)


def conservation() -> dict[str, float]:
    """Largest |mass in the lines - mass at t0 - m_in| over the largest m_in, 0.3 s."""
    t = np.linspace(0.0, 0.3, 151)
    out = {}
    for case in ("fig4b", "fig6b"):
        for label, extra in [("M1 N=1", {}), ("M1 N=32", {"N_L": 32, "N_0": 32}),
                             ("M2 N_L=1", {"model": 2}), ("M2 N_L=32", {"model": 2, "N_L": 32}),
                             ("M1 N=32 adiabatic", {"N_L": 32, "N_0": 32, "capacitance": 2})]:
            residual, m_in = V.mass_residual({**PAPER_CASES[case], **extra}, t)
            out[f"{case} {label}"] = float(np.abs(residual).max() / np.abs(m_in).max())
    return out


def test_times() -> dict[str, list]:
    """[wall seconds, pytest's last line] of each validation test file."""
    out = {}
    for name in TEST_FILES:
        began = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                               f"tests/model/{name}"], cwd=REPO, capture_output=True, text=True)
        last = (done.stdout.strip().splitlines() or [""])[-1]
        out[name] = [time.perf_counter() - began, last]
    return out


def measure(workers: int, results: dict) -> dict:
    """Every step whose key is not in `results` yet (all of them for a fresh run)."""
    began = time.perf_counter()
    results |= {"when": datetime.datetime.now(datetime.timezone.utc).isoformat(
        timespec="seconds"), "commit": _commit(), "machine": f"{platform.machine()}, "
        f"{os.cpu_count()} cores", "workers": workers}
    steps = [("wall", wall_times), ("resonance", resonance_table), ("front", front_table),
             ("rest_modes", rest_modes), ("conservation", conservation),
             ("convergence", lambda: convergence(workers)),
             ("frequency_scan", lambda: frequency_scan(workers)),
             ("maps", lambda: divergence_maps(workers)), ("tests", test_times)]
    for name, step in steps:
        if name not in results:
            results[name] = step()
            print(f"{name} done", flush=True)
            RESULTS.write_text(json.dumps(results, indent=1))
    profiles()
    results["seconds"] = results.get("seconds", 0.0) + time.perf_counter() - began
    return results


def _commit() -> str:
    """HEAD, and whether the core library was built from sources that differ from it: an
    uncommitted change in c_src or fmu counts if its file is older than the library."""
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO, text=True,
                              capture_output=True, check=True).stdout.strip()
        status = subprocess.run(["git", "status", "--porcelain", "c_src", "fmu"], cwd=REPO,
                                text=True, capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    built = core_library().stat().st_mtime
    paths = [REPO / line[3:].split(" -> ")[-1] for line in status.splitlines() if line.strip()]
    included = [path for path in paths if path.exists() and path.stat().st_mtime <= built]
    return head + (" + uncommitted changes in c_src or fmu" if included else "")


def run(workers: int, resume: bool) -> None:
    """Every step into results.json; with `resume`, the steps already there are kept."""
    old = json.loads(RESULTS.read_text()) if resume and RESULTS.exists() else {}
    RESULTS.write_text(json.dumps(measure(workers, old), indent=1))
