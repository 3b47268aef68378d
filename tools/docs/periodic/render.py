"""docs/periodic.md from docs/figures/periodic/results.json (scripts/make_periodic_docs.py
writes both; every number on the page comes from that file)."""

from __future__ import annotations

from collections.abc import Mapping

STUDIES = {"square": "200 frequencies 5-200 Hz, Fig. 4b geometry, square valve, rtol 1e-6",
           "sine": "the same with the sine valve pressure (eq. 30), rtol 1e-8",
           "cases": "the paper's cases (docs/model.md, section 11), rtol 1e-6"}


def _line(printed: str, start: str) -> str:
    return next((line for line in printed.splitlines() if line.startswith(start)), "")


def _agreement(summary: Mapping[str, Mapping]) -> list[str]:
    rows = ["| study | points | periodic against 10 s | simulated rule against 10 s | "
            "10 s runs not repeating to 0.5 % | there, error over their own change "
            "(periodic / simulated) | verdicts differing (periodic / simulated) | largest "
            "multiplier | largest residual | wall, periodic / simulated |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for name, s in summary.items():
        err = s["max_error_percent_settled"]
        own = s["error_over_own_change"]
        differ = " / ".join(str(len(s["verdicts_differ"][k])) for k in ("periodic", "simulate"))
        rows.append(f"| {STUDIES[name]} | {s['points']} x 2 | {err['periodic']:.3f} % | "
                    f"{err['simulate']:.3f} % | {s['unsettled_runs']} | "
                    f"{own['periodic']:.2f} / {own['simulate']:.2f} | {differ} | "
                    f"{s['max_multiplier']:.4f} | {s['max_residual']:.1e} | "
                    f"{s['wall_periodic_s']:.1f} s / {s['wall_simulate_s']:.1f} s |")
    return rows


def _early(data: Mapping[str, Mapping]) -> list[str]:
    rows = ["| configuration | simulated rule | periodic | 10 s run | simulated rule's error "
            "| its mean's error (of the amplitude) | largest multiplier |",
            "|---|---|---|---|---|---|---|"]
    for name, d in data.items():
        rows.append(f"| {name} | {d['simulate'] * 1e-3:.3f} kPa (periodic at "
                    f"{d['simulate_at_s']:.2f} s, {d['simulate_periods']} periods) | "
                    f"{d['periodic'] * 1e-3:.3f} kPa ({d['periodic_periods']} period "
                    f"integrations) | {d['long'] * 1e-3:.3f} kPa | "
                    f"{100 * (d['simulate'] / d['long'] - 1):+.2f} % | "
                    f"{100 * (d['simulate_mean'] - d['long_mean']) / d['long']:+.1f} % | "
                    f"{d['multiplier']:.3f} |")
    return rows


def _paired(data: Mapping[str, Mapping]) -> list[str]:
    rows = ["| periodic scan | against | points | periodic in both | largest amplitude "
            "difference there | verdicts differing | not periodic (simulated / periodic) |",
            "|---|---|---|---|---|---|---|"]
    for mine, d in data.items():
        theirs = mine.removesuffix("-periodic")
        rows.append(f"| {mine} | {theirs} | {d['points']} | {d['both_periodic']} | "
                    f"{d['max_difference_percent']:.2f} % | {d['verdicts_differ']} | "
                    f"{d['not_periodic_simulated']} / {d['not_periodic_shooting']} |")
    disputed = [(mine, x) for mine, d in data.items() for x in d["disputed"]]
    if disputed:
        rows += ["", "Where they differ by more than 0.5 %, runs to 10 s:", "",
                 "| scan | configuration | 10 s run | periodic's error | simulated rule's "
                 "error |", "|---|---|---|---|---|"]
        for mine, x in disputed:
            config = ", ".join(f"{k}={v:.4g}" for k, v in x["config"].items())
            rows.append(f"| {mine} | {config} | {x['long']:.1f} Pa | "
                        f"{100 * x['periodic_error']:+.3f} % | "
                        f"{100 * x['simulate_error']:+.3f} % |")
    return rows


def render(results: Mapping) -> str:
    printed = results["printed"]
    agree = results["agreement"]
    scans = []
    for folder, title in (("scan-periodic", "default parameters (square valve)"),
                          ("scan-sine-periodic", "sine valve pressure, rtol 1e-8"),
                          ("scan-sine-fig6-periodic", "the geometry of figure 6, sine, "
                                                      "rtol 1e-8")):
        text = printed[folder]
        scans += [f"**{title}** ([scan.csv](figures/{folder}/scan.csv)): "
                  f"{_line(text, 'undesirable bands')}; "
                  f"{_line(text, 'nearest acceptable') or 'no target'}; "
                  f"{_line(text, 'flagged')}. {_line(text, 'regime periodic')}.", "",
                  f"![{folder}](figures/{folder}/scan.png)", ""]
    lines = [
        "# The periodic regime by Newton shooting",
        "",
        "`--regime periodic` (in `pam scan`, `pam map`, `pam compare`, `pam convergence` "
        "and `pam reproduce`) computes the periodic orbit itself instead of simulating "
        "the transient until a period repeats: it solves x = Phi_T(x) for the state x at a "
        "PWM period start, Phi_T being one period T = 1/n integrated by the C core "
        "(`python/pam/regime/periodic.py`, on the numerics of "
        "`python/pam/orbits/shooting.py` and the core's period map "
        "`python/pam/regime/core_map.py`). The amplitude is then the orbit's peak to peak "
        "sampled as a simulated period is; the output records the regime, the residual "
        "||Phi_T(x) - x|| (in units of 1e5 Pa and 1 m/s, its largest component) and the "
        "Floquet multipliers (the largest modulus in the CSVs). A point whose orbit is "
        "unstable, or whose response repeats only every k > 1 periods (Phi_kT is tried up "
        "to k = 3), or with a multiplier within 0.05 of -1, is flagged and not reported as "
        "a plain amplitude.",
        "",
        f"Every number below was measured by `scripts/make_periodic_docs.py` on "
        f"{results['made']} ({results['machine']}, {results['workers']} workers; the "
        f"machine was shared, so wall times are indicative); "
        "`bench/periodic.py` measures the speed on its own.",
        "",
        "## How the orbit is found",
        "",
        "- **Start.** The map starts at the first period start after the one-cell "
        "start-up rule's fronts (L/c, L0/c): the orbit is that of the system after them. "
        "A single point is warm-started by 3 periods simulated from rest; in a scan each "
        "point starts from its neighbour's orbit, extrapolated linearly from the last two "
        "(chains of 25 consecutive values, fixed, so that every executor gives the same "
        "numbers); after a point without an orbit, the next starts from the last orbit "
        "found, not cold.",
        "- **Coordinates.** The state's linear invariants (the line masses of Model 1, "
        "Model 2's bladder mass against its pressure, the segmented layouts' delivered "
        "mass m_in) are found as the left null space of the core's Jacobian; the "
        "components they fix are eliminated and restored from their initial values "
        "before every call of the core. With a valve switching time, the valve's opening "
        "at the period start is one more coordinate.",
        "- **Method by state size.** Up to 24 coordinates (the one-cell models: 6 and 4): "
        "Newton with the dense monodromy by forward differences of period integrations, "
        "the neighbour's monodromy as the first (chord) Jacobian, updated by Broyden, "
        "recomputed at the converged point, whose eigenvalues are the multipliers. "
        "Beyond (segmented lines): an Arnoldi process on Jacobian-vector products at the "
        "start point gives the dominant multipliers (Ritz values, until the largest is "
        "known to 0.01) and its products seed an Anderson-accelerated fixed-point "
        "iteration. Newton-Krylov (GMRES) is there as `method='krylov'`; measured, it "
        "costs two to three times Anderson's period integrations on the segmented lines "
        "(`bench/periodic.py`).",
        "- **Tolerance.** The distance to the orbit estimated by the last step, 1e-4 of "
        "1e5 Pa and of 100 m/s (10 Pa, 1 cm/s: a velocity error of 1 cm/s carries about "
        "the acoustic pressure of 10 Pa). The forward-difference step is 3e-3 of the "
        "same scales, well above the integrator's noise at rtol 1e-6 (its step sequence "
        "changes with the initial state).",
        "",
        "## Agreement with runs simulated to 10 s",
        "",
        "Largest |A / A_10s - 1| over both models and every point whose 10 s run repeats "
        "itself to 0.5 % (its last two periods, sample by sample); where it does not "
        "(Model 1's 10-50 Pa above 140 Hz with the sine: the integrator's noise even at "
        "rtol 1e-8), the error over that run's own change from one period to the next "
        "(below 1: within the yardstick's noise); and the points whose verdict "
        "(undesirable or not, |divergence| > 50 %) differs from the 10 s runs':",
        "",
        *_agreement(agree),
        "",
        "Data: [figures/periodic/agreement.csv](figures/periodic/agreement.csv) (every "
        "point: amplitudes of the three, errors, residuals, multipliers, verdicts).",
        "",
        "## Where the simulated rule stops too early",
        "",
        "A narrow supply orifice (`d=0.004`) at 45 Hz fills the bladder slowly while "
        "Model 1 sits near its resonance, whose amplitude follows the mean pressure: "
        "every sample of a period repeats the one before within 0.5 % of the peak to "
        "peak long before the mean has settled, and the simulated rule reports the "
        "amplitude of a transient (`tests/test_periodic.py`). The converged lines "
        "(N_L = N_0 = 32) show the same at high frequency, where many acoustic modes "
        "decay slowly over a period of a few milliseconds:",
        "",
        *_early(results["early_stops"]),
        "",
        "## The scans of docs/reproduction.md, by shooting",
        "",
        "They add to the simulated scans there and replace none (the same parameters "
        "and tolerances); against them:",
        "",
        *_paired(results["against_simulated"]),
        "",
        "The periodic ones carry the residuals and multipliers, and need no rule. A "
        "point flagged 'near period doubling' (a multiplier within 0.05 of "
        "-1, e.g. Model 1 at 182-185 Hz in the geometry of figure 6) keeps its amplitude "
        "and divergence; the flag only takes it out of the "
        "'acceptable' values that --target names.",
        "",
        *scans,
        f"Over two parameters ([map.csv](figures/map-periodic/map.csv)): "
        f"{_line(printed['map-periodic'], 'divergence over')}.",
        "",
        "![map](figures/map-periodic/map.png)",
        "",
        "## The closed loop",
        "",
        "`pam loop-scan --regime periodic` solves for the closed loop's positioning point "
        "the same way, on the loop's own PWM period map (`python/pam/loop/period_map.py`): "
        "pam.fmu's, muscle.fmu's and controller.fmu's units stepped in one process by the "
        "co-simulation runners' scheme (`c_src/core/pam_loop.c`, `python/pam/loop/in_process.py`), "
        "whose state at a period start, the three units' and the values passed between "
        "them, is the map's: pam's state reduced as above, the muscle's lift and "
        "velocity (scaled by 0.1 mm and 1 mm/s), the values passed and the controller's "
        "own, the times the section's. Two things differ from pam's own map, both "
        "measured (`tests/test_loop_periodic.py`): the loop's slowest multipliers are "
        "0.97 to 0.99, so Anderson also waits for the residual ||Phi_T(x) - x|| to be "
        "below 2e-5 before it stops; and the units run at rtol 1e-8, since at 1e-6 the "
        "lift's integration noise (1e-6 of the lift, 70 nm) is larger than the tolerance "
        "on it, and the orbit's vibration lands up to 8 % off a long run's. A cold start "
        "simulates 0.5 s from rest first (2 s and 8 s if that gives no stable orbit). The "
        "scan against 10 s runs is docs/closed-loop.md, section 10.",
        "",
    ]
    return "\n".join(lines)
