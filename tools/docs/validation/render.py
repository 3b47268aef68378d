"""The Markdown of docs/validation.md, rendered from the measured results
(results.json) that make_validation_docs.py writes."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "python"))

from make_validation_docs import (  # noqa: E402
    CASES,
    CI_RULE,
    CONVERGED,
    DOC_RULE,
    MAP_L0,
    MAP_N,
    OUT,
)
from validation_tables import (  # noqa: E402
    convergence_section,
    front_section,
    kpa,
    map_stats,
    one_cell_rows,
    pct,
    peaks,
    resonance_section,
    series,
)

from pam import regime  # noqa: E402
from pam.acoustics import line_modes as M  # noqa: E402
from pam.engine import params  # noqa: E402
from pam.model import PAPER_CASES  # noqa: E402
from pam.regime import Settings  # noqa: E402
from pam.studies import validation as V  # noqa: E402


def render(data: dict) -> str:
    wall = data["wall"]
    one_cell, numbers = one_cell_rows(data)
    stats = map_stats(data)
    scan = data["frequency_scan"]
    rest = data["rest_modes"]
    conv = f"M1 N={CONVERGED}"
    ratio = {case: {m: series(data, case, f"{m} adi doc")[64] / series(data, case,
                                                                         f"{m} iso doc")[64]
                    for m in ("M1", "M2")} for case in CASES}
    m1_ratio = [r["M1"] for r in ratio.values()]
    m2_ratio = [r["M2"] for r in ratio.values()]
    within = max(abs(series(data, c, "M1 iso doc")[32] / series(data, c, "M1 iso doc")[128]
                     - 1) for c in CASES)
    cons = data["conservation"]
    iso = max(v for k, v in cons.items() if "adiabatic" not in k)
    adi = min(v for k, v in cons.items() if "adiabatic" in k)
    tests = data["tests"]
    f4, f6 = numbers["fig4b"], numbers["fig6b"]
    v4 = params.full(PAPER_CASES["fig4b"])
    a_iso = M.wave_speed(v4)
    quarter = [M.quarter_wave(j, a_iso, v4["L"] + v4["L0"]) for j in (1, 2, 3, 4)]
    half = [M.half_wave(j, a_iso, v4["L0"]) for j in (1, 2)]
    low, second = rest["M1 N=1"][1], rest[conv][1]
    orders = [V.observed_order([series(data, c, "M1 iso doc")[n] for n in (16, 32, 64)])[0]
              for c in CASES]
    table = np.genfromtxt(OUT / "map_paper.csv", delimiter=",", names=True)
    flagged = (table["periodic1"] == 0) | (table["periodic2"] == 0) | (table["A2_near_zero"] == 1)
    flagged_a1 = max(table["A1_Pa"][flagged], default=0.0)
    only_a1 = bool(np.all(table["periodic1"][flagged] == 0)
                   and np.all(table["periodic2"][flagged] == 1)
                   and np.all(table["A2_near_zero"][flagged] == 0))
    text = [
        "# Validation of the segmented lines against analytic acoustics",
        "",
        "docs/model.md, section 13 generalises the paper's one-cell lines to N segments (a "
        "staggered finite-volume scheme of the 1-D gas-dynamics equations). This page "
        "checks that generalisation against analytic results, measures how the amplitude "
        "of `p2` converges in N for every paper case, and states where the paper's "
        "one-cell Model 1 agrees with the converged model and where it does not.",
        "",
        f"Every number here was measured by `scripts/make_validation_docs.py` on "
        f"{data['when']} (core at commit {data['commit']}; {data['machine']}, "
        f"{data['workers']} worker processes; the machine was shared with other jobs, so "
        "wall times are indicative), all at the FMU's default rtol 1e-6, and is kept in "
        "`docs/figures/validation/results.json` with CSVs of every figure beside it.",
        "",
        "## The tests (CI)",
        "",
        "| file | what | tolerance | can fail? | measured |",
        "|---|---|---|---|---|",
        "| tests/test_validation_resonance.py | two lowest modes of a lossless closed-end "
        "line fed at imposed pressure, eigenvalues of the analytic Jacobian, N = 16, 32, "
        "64, both lines, both capacitance options; N = 1 against sqrt(2)a/(2 pi Lx) | 1 % "
        "| N = 4, N = 1 and a wrong wave speed are shown to fail | "
        f"{tests['test_validation_resonance.py'][0]:.1f} s, "
        f"{tests['test_validation_resonance.py'][1]} |",
        "| tests/test_validation_front.py | 1 % pressure step, N = 64: closed end before "
        "0.85 Lx/a and by 1.1 Lx/a; the same along the line in `pam profile` | < 1 % of "
        "the step before, > 50 % by | N = 8 is shown to fail | "
        f"{tests['test_validation_front.py'][0]:.1f} s, {tests['test_validation_front.py'][1]} |",
        "| tests/test_validation_convergence.py | every paper case, Model 1, amplitude of "
        "`p2` in the periodic regime at N = 32 and 64; `pam convergence` | < 5 % | N = 1 → 2 "
        f"is shown to fail | {tests['test_validation_convergence.py'][0]:.1f} s, "
        f"{tests['test_validation_convergence.py'][1]} |",
        "| tests/test_validation_conservation.py | isothermal mL + m − (mL + m)(t0) = m_in, "
        "from the locals and from the node pressures; Model 1 and 2, N = 1 to 32, sine "
        "and square | 1e-9 of max m_in | the adiabatic option is shown to fail | "
        f"{tests['test_validation_conservation.py'][0]:.1f} s, "
        f"{tests['test_validation_conservation.py'][1]} |",
        "| tests/test_segments_fmu.py | through the FMU: N = 1 set explicitly is "
        "bit-identical; N_0 > 1 with Model 2 is fmi2Error at fmi2ExitInitializationMode; "
        "segmented FMU = core; Model 2 with N_L > 1 runs | bit for bit; 1e-9 | — | "
        f"{tests['test_segments_fmu.py'][0]:.1f} s, {tests['test_segments_fmu.py'][1]} |",
        "",
        "(Times include Python's start-up and the FMU's unpacking; the convergence test "
        "runs its 12 simulations on all cores.)",
        "",
        "## 1. Lossless resonance",
        "",
        "A closed-end line fed at imposed pressure is built from the model's own parts "
        "(`pam.studies.validation.lossless_line`), so that nothing but the line is tested:",
        "",
        "- **pipeline**: Model 2's pipeline. The valve pressure is constant (waveform 3) and "
        "enters through a supply orifice of d = 0.1 m, zeta = 1. Near zero pressure "
        "difference the regularised orifice is linear with conductance "
        "1.5 beta sqrt(2p/dp_reg), about 1e4 times the line's characteristic admittance "
        "fL/a: the inlet node is held at pS (a pressure-release end), and a resistive "
        "boundary that small only damps (by less than 1e-4 of the frequency), it does not "
        "shift. The far end feeds the lumped bladder through d1 = 1 µm, a leak of 3e-7 "
        "of the admittance: a closed end. Nothing else couples to the line. This is "
        "cleaner than feeding the bladder from a short pipeline, because no second line "
        "is involved; the bladder is tested too, below.",
        "- **bladder**: Model 1's bladder line, fed through the same large orifice, a 1 mm "
        "pipeline (N_L = 1, the bladder's diameter) and an equally large d1 (zeta1 = 1). "
        "The pipeline lengthens the line acoustically: Lx = L0 + L = 2.001 m.",
        "",
        "lambda = 0; the quadratic friction would not enter a linearisation at rest anyway "
        "(its slope at v = 0 is zero). Every pressure starts at 0.5 MPa with the gas at "
        "rest, an equilibrium (checked: the right-hand side is zero there). The modes are "
        "the eigenvalues of `core.linearise`'s analytic Jacobian with |Re| < 1 % of Im; "
        "the N = 1 case is linearised after the start-up rule's front times. The "
        "capacitance option sets a = sqrt(R T_S) = 290.0 m/s or sqrt(k R T_S) = 343.1 m/s.",
        "",
        *resonance_section(data),
        "",
        "## 2. Front arrival",
        "",
        "The inlet pressure steps by 1 % of the rest pressure at t = 0 (a large step "
        "would travel as a shock, faster than a: an isothermal shock's Mach number is "
        "sqrt(p_after/p_before)). The closed end, isothermal:",
        "",
        *front_section(data),
        "",
        "With N = 64 the closed end is quiet (rise < 1e-4 of the step) until 0.85 Lx/a and "
        "has doubled the step (total reflection) by 1.1 Lx/a. N = 8 spreads the front "
        "ahead of itself: the scheme's dispersion. The one-cell bladder line shows no rise "
        "before 0.85 Lx/a only because its start-up rule freezes p2 until L0/c = "
        "0.85 L0/a (c = 340 m/s against a = 290 m/s). Behind the front the closed end "
        "rings about twice the step: the scheme has no numerical dissipation.",
        "",
        "![front](figures/validation/front.png)",
        "",
        "## 3. Conservation",
        "",
        f"Isothermal, mL + m − (mL + m at t0) − m_in stays below {iso:.1e} of the largest "
        "m_in (fig4b and fig6b, 0.3 s, Model 1 N = 1 and 32, Model 2 N_L = 1 and 32): "
        "round-off, because the balance is a linear invariant of the right-hand side, which "
        "BDF keeps exactly. For N = 1 the local m_in is mL + m − m(t0) of the mass states, "
        "so the check counts the gas from the node pressures instead (half a segment at "
        "each end). The adiabatic option multiplies every dp/dt by k: the node pressures "
        f"then count k times the delivered mass (measured: residual {adi:.2f} of m_in), "
        "as docs/model.md, section 13 says, and the check is for the isothermal option only.",
        "",
        "## 4. Convergence in N, every paper case",
        "",
        "Amplitude: peak to peak of `p2` (kPa) over one PWM period in the periodic regime: "
        f"{regime.describe(Settings(rule=DOC_RULE))}. N = 1 is the paper's model itself "
        "(Model 1: N_L = N_0 = N; Model 2: N_L = N). fig7 compares the force F2 = f0 p2, "
        "whose amplitude is f0 times that of p2: the same convergence.",
        "",
        "This is the rule of every `pam` subcommand and of the CI test (pam.criteria."
        f"RepeatRule, by default within {100 * CI_RULE.rel_change:g} % on 64 samples a "
        f"period), here tightened to {100 * DOC_RULE.rel_change:g} % on "
        f"{DOC_RULE.samples}. It compares whole periods sample by sample, so a run whose "
        "amplitude has settled while its mean still drifts (the bladder still filling) is "
        "not yet periodic.",
        "",
        f"All cases pass the 5 % criterion with a wide margin. Model 1's N = 32 amplitude "
        f"is within {100 * within:.1f} % of its N = 128 amplitude in every case. The "
        "observed order of the amplitude from N = 16, 32, 64 is not meaningful, though: "
        f"for Model 1 it ranges from {min(orders):.1f} to {max(orders):.1f} over the cases, "
        "because the differences (0.1 to 2 %) neither shrink steadily nor keep their sign "
        "(the sequence is not in its asymptotic range). The scheme is second order for "
        "small waves (section 1); the periodic `p2` here carries steep fronts (valve "
        "pressure 0.1 to 0.5 MPa, steepening over metres), and the non-dissipative scheme "
        "rings behind them at the grid scale, which moves the peaks by about 1 % as N "
        "changes. Model 2 converges smoothly and fast: its lumped bladder filters "
        "the ringing.",
        "",
        *convergence_section(data),
        "## 5. The paper's one-cell model against the converged model",
        "",
        "Isothermal, amplitudes of `p2` in kPa (section 4's rule); divergence "
        "(A1 − A2)/A2. \"Converged\" is N = 64 on every line (for Model 2 the pipeline).",
        "",
        *one_cell,
        "",
        "**Amplitude.** The one-cell Model 1 agrees with the converged model to within "
        f"{max(abs(numbers[c]['err']) for c in ('fig4a', 'fig6a')):.0f} % for fig4a "
        "(L0 = 1 m) and fig6a (n = 15 Hz), and understates fig6b by "
        f"{abs(numbers['fig6b']['err']):.0f} %. For the three cases with a "
        "2 m bladder at 40 Hz (fig4b, fig5a, fig7) it overstates the amplitude by "
        f"{min(numbers[c]['err'] for c in ('fig4b', 'fig5a', 'fig7')):.0f} to "
        f"{max(numbers[c]['err'] for c in ('fig4b', 'fig5a', 'fig7')):.0f} %: fig4b "
        f"{kpa(f4['one'])} kPa against {kpa(f4['conv'])} kPa; fig6b {kpa(f6['one'])} "
        f"against {kpa(f6['conv'])} kPa. Model 2 hardly depends on N_L at these "
        "frequencies. So the large divergences of the paper's algorithm at 40 Hz are "
        f"mostly the one-cell model's own: fig4b {pct(f4['div_paper'], 0)} with the "
        f"paper's models, {pct(f4['div_conv'], 0)} converged. Neither reproduces the "
        "paper's stated divergences (docs/model.md, section 11 says why that is not expected).",
        "",
        "**Where its resonances sit.** Linearised at rest at 0.3 MPa (the orifices then in "
        "their regularised linear band, nearly transparent, so the two lines act as one "
        "4 m line), the Fig. 4b system's lowest modes are "
        + ", ".join(f"{f:.1f}" for f in rest[conv]) + " Hz converged (quarter waves of "
        "4 m: " + ", ".join(f"{f:.1f}" for f in quarter) + " Hz), and "
        + " and ".join(f"{f:.1f}" for f in rest["M1 N=1"]) + " Hz with one cell per line: "
        f"its second mode sits {100 * (1 - low / second):.0f} % low, "
        f"{100 * abs(low / v4['n'] - 1):.0f} % from the paper's {v4['n']:g} Hz. In operation "
        "(amplitude against n below, the rest of the parameters Fig. 4b's) the one-cell "
        f"Model 1 peaks at {peaks(scan['n'], scan['M1 N=1'])}; the converged one at "
        f"{peaks(scan['n'], scan[conv])}, near the bladder's closed–closed half waves "
        f"j a/(2 L0) = {half[0]:.1f} and {half[1]:.1f} Hz (in operation the orifice, with "
        "large pressure drops across it, is far less transparent than at rest). Above "
        "about 60 Hz the one-cell model (and Model 2 with N_L = 1) filters the valve "
        "pressure away, "
        f"{kpa(scan['M1 N=1'][-1])} kPa at 200 Hz, where the converged model still swings "
        f"by {kpa(scan[conv][-1])} kPa: a one-cell line has no standing waves to carry it.",
        "",
        "![frequency scan](figures/validation/frequency_scan.png)",
        "",
        "## 6. Isothermal against adiabatic",
        "",
        "The adiabatic option raises the converged amplitudes by "
        f"{pct(100 * (min(m1_ratio) - 1), 0)} to {pct(100 * (max(m1_ratio) - 1), 0)} "
        "(Model 1) and "
        f"{pct(100 * (min(m2_ratio) - 1), 0)} to {pct(100 * (max(m2_ratio) - 1), 0)} "
        "(Model 2), case by case in section 4's tables: every capacitance is 1/k of the "
        "isothermal one, and the wave speed rises by sqrt(k), which moves the resonances "
        "by 18 %. The option is the small-signal adiabatic approximation (docs/model.md "
        "section 13); these oscillations are not small, and the real gas exchanges heat "
        "with the walls, so the truth lies between. That spread is larger than the "
        "discretisation error of N ≥ 16.",
        "",
        "## 7. Resonance map",
        "",
        f"Divergence (A1 − A2)/A2 over the PWM frequency n ({len(MAP_N)} values, "
        f"geometric, {MAP_N[0]:g} to {MAP_N[-1]:g} Hz) and the bladder length L0 "
        f"({len(MAP_L0)} values, {MAP_L0[0]:g} to {MAP_L0[-1]:g} m), default pipeline "
        "(L = 2 m, D_L = 0.01 m), sine valve pressure, isothermal; "
        f"{len(MAP_N) * len(MAP_L0)} points per map, run with pam.studies.scans's machinery "
        "and "
        "the default periodic rule of every subcommand (a whole period repeating to "
        f"{100 * CI_RULE.rel_change:g} % on 64 samples). Left, the paper's algorithm with "
        "its own models; right, the converged "
        f"distributed model (N_L = N_0 = {CONVERGED}) against Model 2 on the same "
        f"converged pipeline (N_L = {CONVERGED}), so that the divergence measures the "
        "bladder's waves only. Black contour: |divergence| = 50 %, the default threshold "
        "of an undesirable frequency; crosses: flagged (not periodic, or A2 near zero). "
        "`map_converged_vs_paper_M2.csv` also has the converged Model 1 against the "
        "paper's Model 2.",
        "",
        "![resonance map](figures/validation/resonance_map.png)",
        "",
        f"The verdict \"undesirable\" (|divergence| > 50 %) of the paper's models agrees "
        f"with the converged models' at {stats['agree']:.0f} % of the "
        f"{stats['points']} points. The paper's models miss {stats['missed']} "
        f"undesirable points and raise {stats['false']} false alarms. Up to n = 15 Hz "
        f"the two maps differ by at most {stats['low_gap']:.0f} percentage points. Above that "
        "they part: the one-cell map has a ridge along its spurious resonance (up to "
        f"{pct(stats['max_p'], 0)}) and turns negative at high n (down to "
        f"{pct(stats['min_p'], 0)}, its Model 1 filters more than Model 2), while the "
        f"converged divergence grows with n to {pct(stats['max_c'], 0)}, the bladder's "
        f"standing waves against a lumped volume. Flagged points: {stats['flag_p']} in the "
        "paper's map" + (", all of them its one-cell Model 1 \"not periodic\", where "
                          f"its amplitude is at most {flagged_a1:.0f} Pa (solver noise "
                          "decides the period to period change)" if only_a1 else "")
        + f"; {stats['flag_c']} in the converged map.",
        "",
        "## 8. Cost",
        "",
        "fig4b, 0.5 s simulated on a 1 ms grid (every point a solver stop), best of three:",
        "",
        "| model | " + " | ".join(wall) + " |",
        "|---" * (len(wall) + 1) + "|",
        "| wall, s | " + " | ".join(f"{v:.3f}" for v in wall.values()) + " |",
        "",
        f"N = 32 costs {wall['M1 N=32'] / wall['M1 N=1']:.0f} times N = 1 "
        f"({wall['M1 N=32']:.3f} s against {wall['M1 N=1']:.4f} s); N = 64, "
        f"{wall['M1 N=64'] / 0.5:.2f} s per simulated second.",
        "",
        "## 9. The profiles",
        "",
        "`pam profile` draws the pressure at every node over position (pipeline 0..L, "
        "bladder L..L+L0) and time. Under the default square PWM the first front crosses "
        "the pipeline at a, is partly reflected at the PAM orifice, and the bladder's "
        "closed end reflects what enters; in fig4b's periodic regime the waves keep "
        "travelling. The alternate-node stripes behind steep fronts are the grid-scale "
        "ringing of section 4.",
        "",
        "![profile, square PWM](figures/validation/profile_square.png)",
        "",
        "![profile, fig4b](figures/validation/profile_fig4b.png)",
        "",
        "Regenerate: `.venv/bin/python scripts/make_validation_docs.py` "
        f"(this run: {data['seconds'] / 60:.0f} min; `--render-only` re-renders this page "
        "from results.json).",
        ""]
    return "\n".join(text)

