"""The core on its own: method, order and tolerance at N = 1 (Fig. 4b geometry, Model 1,
square and sine), the scipy reference on the same runs, and the candidate defaults
on every paper case."""

from __future__ import annotations

from bench.core_runs import (
    ADAMS,
    BDF,
    METHOD,
    WAVES,
    References,
    core_point,
    ladder,
    scipy_point,
    setting,
)
from bench.report import Target, md_table
from pam.model import PAPER_CASES

SOLVER_LADDER = [(BDF, 5), (BDF, 4), (BDF, 3), (ADAMS, 5), (ADAMS, 4), (ADAMS, 3),
                 (ADAMS, 2)]
RTOL_LADDER = [3e-5, 2e-5, 1e-5, 5e-6, 3e-6, 1e-6]
SCIPY_RTOLS = [1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7]
CORE_GOAL, SCIPY_GOAL, ERR_GOAL = 500.0, 50.0, 50.0


def solver_study(refs: References, reps: int) -> tuple[str, dict]:
    """Every method, order and rtol on both waveforms; the fastest setting whose worst
    error over the two is within ERR_GOAL."""
    results, best = ladder([(solver, order, rtol) for solver, order in SOLVER_LADDER
                            for rtol in RTOL_LADDER],
                           {wf: {"model": 1, "waveform": wf} for wf in WAVES}, 1.0, refs,
                           reps, ERR_GOAL)
    rows = [[METHOD[solver], order, f"{rtol:.0e}"] + [
        x for p in results[(solver, order, rtol)].values()
        for x in (p["ms_per_s"], p["err"], p["steps"], p["etf"], p["ncf"])]
        for (solver, order, rtol) in results]
    head = ["method", "max_order", "rtol"] + [
        f"{w} {c}" for w in WAVES.values()
        for c in ("ms/s", "err Pa", "steps/s", "etf/s", "ncf/s")]
    return md_table(head, rows), {"best": best, "results": results}


def scipy_ladder(refs: References, reps: int) -> dict:
    return {(wf, rtol): scipy_point({"model": 1, "waveform": wf}, 1.0, rtol, refs, reps)
            for wf in WAVES for rtol in SCIPY_RTOLS}


def headline(study: dict, sp: dict) -> tuple[str, list[Target]]:
    """The fastest setting at <= 50 Pa against scipy's loosest rtol at the same or
    better error, per waveform; the targets read the worse waveform."""
    if study["best"] is None:
        return "No setting of the ladder reaches 50 Pa on both waveforms.", []
    _, solver, order, rtol = study["best"]
    rows, rates, ratios, cpu_rates = [], [], [], []
    for wf, name in WAVES.items():
        c = study["results"][(solver, order, rtol)][wf]
        fits = [(r, s) for (w, r), s in sp.items() if w == wf and s["err"] <= c["err"]]
        if fits:
            r, s = min(fits, key=lambda rs: rs[1]["ms_per_s"])
        else:
            r, s = float("nan"), {"ms_per_s": float("nan"), "err": float("nan")}
        rates.append(1e3 / c["ms_per_s"])
        cpu_rates.append(c["cpu_rt"])
        ratios.append(s["ms_per_s"] / c["ms_per_s"])
        rows.append([name, setting(solver, order, rtol), c["ms_per_s"], 1e3 / c["ms_per_s"],
                     c["err"], f"{r:.0e}", s["ms_per_s"], s["err"], ratios[-1]])
    default = study["results"].get((BDF, 5, 1e-6))
    note = ""
    if default:
        note = ("\n\nThe FMU's default (BDF q<=5 rtol 1e-6) on the same runs: " + ", ".join(
            f"{WAVES[wf]} {p['ms_per_s']:.3g} ms/s ({1e3 / p['ms_per_s']:.0f} sim s per "
            f"wall s), {p['err']:.3g} Pa" for wf, p in default.items()) + ".")
    text = md_table(
        ["waveform", "core setting", "core ms/s", "core sim s per wall s", "core err Pa",
         "scipy LSODA rtol (loosest at <= core err)", "scipy ms/s", "scipy err Pa",
         "scipy/core"], rows) + note + "\n\nscipy LSODA ladder (1 s): " + ", ".join(
        f"{WAVES[wf]} rtol {r:.0e}: {s['ms_per_s']:.0f} ms/s, {s['err']:.1f} Pa"
        for (wf, r), s in sp.items())
    label = setting(solver, order, rtol)
    return text, [
        Target("core at <= 50 Pa, Fig. 4b, Model 1, square and sine (the slower)", CORE_GOAL,
               min(rates), "sim s per wall s",
               detail=f"{label}; {min(cpu_rates):.3g} per CPU s"),
        Target("... against scipy at the same or better error (the lower)", SCIPY_GOAL,
               min(ratios), "x", detail="scipy LSODA, loosest rtol at <= the core's error")]


def paper_cases(refs: References, reps: int) -> str:
    """Every paper case at rtol 1e-6, 0.5 s: the candidate defaults side by side."""
    configs = ((BDF, 5), (ADAMS, 5), (ADAMS, 3))
    rows = []
    for case in sorted(PAPER_CASES):
        for model in (1, 2):
            for wf in WAVES:
                params = PAPER_CASES[case] | {"model": model, "waveform": wf}
                row: list[object] = [f"{case} M{model} {WAVES[wf]}"]
                for solver, order in configs:
                    pt = core_point(params | {"solver": solver, "max_order": order}, 0.5,
                                    1e-6, refs, reps)
                    row += [pt["ms_per_s"], pt["err"]]
                rows.append(row)
    tot = [sum(r[i] for r in rows) for i in range(1, 7)]  # type: ignore[misc]
    worst = [max(r[i] for r in rows) for i in range(1, 7)]  # type: ignore[type-var]
    rows.append(["sum of ms/s; max err", tot[0], worst[1], tot[2], worst[3], tot[4], worst[5]])
    head = ["case (0.5 s, rtol 1e-6)"]
    for solver, order in configs:
        head += [f"{METHOD[solver]} q<={order} ms/s", "err Pa"]
    return md_table(head, rows)
