"""The prose of docs/validation.md, section 10, around the tables of
bergh_tijdeman_text.py; every number in it is read from results.json."""

from __future__ import annotations

from bergh_tijdeman_text import OPTIONS, meets, stokes_reynolds, worst
from make_bergh_tijdeman import SMALL

FIGURES = "figures/bergh_tijdeman"


def _max_abs(values: list[float | None]) -> float:
    return max(abs(v) for v in values if v is not None)


def _peak_errors(m: dict, field: str) -> list[float | None]:
    return [p[field] for p in m["peaks"]]


def nonlinear(data: dict, name: str) -> dict:
    """The amplitude series of `name` at its first peak: the largest Re still linear, and
    the errors beyond."""
    runs = sorted((c for c in data["checks"] if c["geometry"] == name and c["reynolds"]),
                  key=lambda c: c["delta"])
    first = data["geometries"][name]["full"][str(data["n_used"])]["peaks"][0]
    runs = [c for c in runs if abs(c["freq"] / first["freq"] - 1) < 1e-9]
    linear = [c for c in runs if c["reynolds"] < 2300]
    beyond = [c for c in runs if c["reynolds"] >= 2300]
    return {"wo": first["wo"], "linear_re": max(c["reynolds"] for c in linear),
            "linear_error": _max_abs([c["amplitude_error"] for c in linear]),
            "beyond": [(c["amplitude_error"], c["reynolds"], c["delta"]) for c in beyond],
            "stokes": stokes_reynolds(beyond[0], data)}


def words(data: dict, tables: dict[str, list[str]]) -> list[str]:
    geo = data["geometries"]
    n = str(data["n_used"])
    full = {name: g["full"][n] for name, g in geo.items()}
    rms = [m["rms"] for m in full.values()]
    amp = _max_abs([e for m in full.values() for e in _peak_errors(m, "amplitude_error")])
    freq = _max_abs([e for m in full.values() for e in _peak_errors(m, "frequency_error")])
    all_met = all(meets(m) for m in full.values())
    overdamped = [name for name, m in full.items() if not m["peaks"]]
    coarse = [name for name, g in geo.items() if not meets(g["full"]["32"])]
    grid_worst = max(geo, key=lambda name: geo[name]["grid"]["rms"])
    grid_rms = geo[grid_worst]["grid"]["rms"]
    grid_rms_peaked = max(g["grid"]["rms"] for name, g in geo.items() if name not in overdamped)
    kernel_freq = [e for g in geo.values() for e in _peak_errors(g["kernels"], "frequency_error")
                   if e is not None]
    caps = {name: g["end_caps"] for name, g in geo.items()}
    caps_amp = max(caps, key=lambda k: abs(worst(caps[k], "amplitude_error") or 0))
    caps_freq = max(caps, key=lambda k: abs(worst(caps[k], "frequency_error") or 0))
    quasi_met = [f"{name} {OPTIONS[k]}" for name, g in geo.items() for k, m in g["quasi"].items()
                 if meets(m)]
    q21 = [g["quasi"]["21"]["rms"] for g in geo.values()]
    q22 = [g["quasi"]["22"]["rms"] for g in geo.values()]
    wos = [w for g in geo.values() for w in g["wo_lossless"]]
    ratios = [g["ratio"] for g in geo.values()]
    small = [c for c in data["checks"] if c["delta"] == SMALL]
    linear = [c for c in data["checks"] if c["reynolds"] < 2300]
    kernel_shift = [p["frequency_error"] for g in geo.values() for p in g["kernels"]["peaks"]
                    if p["wo"] > 4]
    sharp = [name for name, m in full.items() if m["rms"] > 0.01]
    gains = [g["full"][n]["peaks"][0]["amplitude"] for name, g in geo.items() if name in sharp]
    q_freq = [p["frequency_error"] for g in geo.values() for k in ("21", "22")
              for p in g["quasi"][k]["peaks"] if p["frequency_error"] is not None]
    q_amp = [p["amplitude_error"] for g in geo.values() for k in ("21", "22")
             for p in g["quasi"][k]["peaks"] if p["amplitude_error"] is not None]
    onset = nonlinear(data, "G11")
    engine = "pam.fmu through fmpy" if data["engine"] == "fmu" else "the cffi core"
    return [
        "## 10. Against Bergh and Tijdeman (1965): unsteady friction and wall heat",
        "",
        "The system is Model 2 as `pam.acoustics.small_signal.tube_case` builds it (`pam "
        "bergh-tijdeman` draws the same comparison for any geometry): the pipeline is the "
        "tube (`L`, `D_L`, `N_L` segments), the lumped bladder the end volume (a cylinder as "
        "long as it is wide, `L0` = `D0`), both orifices transparent (`d` = `d1` = 0.1 m, "
        "`zeta` = `zeta1` = 1), every pressure at `p_init`, the gas the FMU's air. The "
        "response is p2/p12, the volume's pressure over the tube's inlet node, from the "
        "core's analytic Jacobian (`pam.acoustics.small_signal`); the inlet orifice drops "
        "out of it. "
        "The reference is Bergh and Tijdeman's formula with the exact laminar tube "
        "(Womersley's momentum impedance, radial heat conduction to an isothermal wall, "
        "Pr = 0.71) ending in a volume that conducts heat as a long cylinder of the "
        "bladder's radius `D0`/2, which is what `capacitance` = 3 makes of the lumped "
        "bladder (`pam.acoustics.bergh_tijdeman`, tested against its limits in "
        "tests/test_bergh_tijdeman.py). Band: 1200 evenly spaced frequencies up to 1.1 "
        "times the third inviscid adiabatic resonance. rms: of |H|/|H_ref| − 1 over the "
        "band. Peaks: the reference's three lowest local maxima, each refined, matched with "
        "the core's nearest within 20 %. Targets: rms ≤ 5 %, each peak within 3 % in "
        "amplitude and 1 % in frequency.",
        "",
        f"Measured by `scripts/make_bergh_tijdeman.py` on {data['when']} "
        f"({data['seconds'] / 60:.0f} min for the responses, "
        f"{data['check_seconds'] / 60:.0f} min for the time-domain checks, on the shared "
        "2-core machine); the numbers are in `docs/figures/bergh_tijdeman/results.json`, "
        "each response in a CSV beside it.",
        "",
        "### The geometries",
        "",
        f"Shear wave numbers Wo = R sqrt(omega/nu) from {min(wos):.1f} to {max(wos):.0f} at "
        f"the inviscid resonances, volume ratios from {min(ratios):g} to {max(ratios):g}. "
        f"{', '.join(overdamped)} are overdamped (the viscous layer fills the tube): no "
        "resonance peak, only the rms applies. G12 is the FMU's default pipeline (2 m, "
        "10 mm) at 3 bar ending in the default bladder's volume.",
        "",
        *tables["geometries"],
        "",
        f"### Friction 3, capacitance 3, N_L = {n}",
        "",
        "Peak errors: amplitude, frequency.",
        "",
        *tables["results"],
        "",
        ("Every geometry meets every target" if all_met else "Not every geometry meets the "
         "targets") + f": rms {100 * min(rms):.2f} to {100 * max(rms):.2f} %, every peak "
        f"within {100 * amp:.2f} % in amplitude and {100 * freq:.2f} % in frequency.",
        "",
        "![responses](" + FIGURES + "/responses.png)",
        "",
        "### Converged in N",
        "",
        *tables["convergence"],
        "",
        f"From N = 128 to 256 no peak error moves by more than the column above says, far "
        f"inside the targets: N = {n} is converged. N = 32 misses a target in "
        f"{', '.join(coarse) or 'no geometry'}: the grid error grows with the sharpness of "
        "the resonances (its share of the rms falls as 1/N^2; the peaks hardly move).",
        "",
        "### What is left, measured",
        "",
        "The errors multiply: core/exact = (core/kernels) × (kernels/exact), where "
        "'kernels' is Bergh and Tijdeman's formula with the core's fitted sums of "
        "exponentials (c_src/pam/pam_kernels.c) in place of the exact functions: no grid, no "
        "time stepping. 'Closed volume' is the exact formula with a closed cylinder as long "
        "as it is wide, whose end caps conduct too "
        "(`pam.acoustics.bergh_tijdeman.closed_cylinder`), "
        "against the long cylinder that both the core and the reference above take.",
        "",
        *tables["decomposition"],
        "",
        f"- **The kernels.** The grid's share is at most {100 * grid_rms_peaked:.2f} % rms "
        f"where there are resonances ({100 * grid_rms:.2f} % for {grid_worst}, "
        "overdamped, where the response falls by three orders of magnitude over the band"
        "); the rest is the kernels'. Their impedance has a relative "
        "error of 0.37 % over Wo 0.3 to 100 (the fit's table in c_src/pam/pam_kernels.c), "
        f"which shifts every resonance with Wo above 4 by {100 * min(kernel_shift):+.2f} "
        f"to {100 * max(kernel_shift):+.2f} % in frequency (the kernels alone: "
        f"{100 * min(kernel_freq):+.2f} % at the lowest peak, Wo 2.3). Where the rms "
        f"exceeds 1 % ({', '.join(sharp)}) the first peaks have gains of "
        f"{min(gains):.0f} to {max(gains):.0f}; on their flanks a shift that small moves |H| "
        "by several per cent: that is where the worst pointwise errors sit (figure below), "
        "and why the rms grows with Wo. The same file says a seventh term would bring the "
        "impedance's error to 0.09 %.",
        f"- **The volume's shape.** The end caps make a compact volume more nearly "
        f"isothermal: up to {100 * worst(caps[caps_amp], 'amplitude_error'):+.1f} % at a "
        f"peak in amplitude ({caps_amp}) and "
        f"{100 * worst(caps[caps_freq], 'frequency_error'):+.1f} % in frequency "
        f"({caps_freq}, a large volume at low Wo). Neither the core nor the reference models "
        "them: for a compact end volume that is the model's error, of the order of the "
        "targets; for the PAM's bladder (L0/D0 = 200 at the defaults) it vanishes.",
        "- **The grid** converges as shown above.",
        "- **The amplitude**: the linearisation holds only while the lines stay laminar "
        "(below).",
        "",
        "![errors](" + FIGURES + "/errors.png)",
        "",
        "### The quasi-steady options",
        "",
        "Each cell: rms; worst peak amplitude error; worst peak frequency error (✗: a "
        "target missed). At N = " + n + ", against the same exact reference.",
        "",
        *tables["quasi"],
        "",
        "Friction 1 (constant lambda) is quadratic in the velocity, so at rest it has no "
        "slope: its small-signal lines are undamped and their resonances unbounded. "
        "Friction 2 damps with steady Poiseuille shear and no added inertia: with the "
        f"isothermal gas (capacitance 1) the rms is {100 * min(q21):.0f} to "
        f"{100 * max(q21):.0f} %, with the adiabatic one (capacitance 2) "
        f"{100 * min(q22):.0f} to {100 * max(q22):.0f} %, the resonances "
        f"{100 * min(q_freq):+.0f} to {100 * max(q_freq):+.0f} % off in frequency and "
        f"up to {100 * max(q_amp):+.0f} % in amplitude (too little damping in the wider "
        "tubes). "
        + ("No combination meets the targets anywhere." if not quasi_met else
           f"Only {', '.join(quasi_met)} meets them.")
        + f" Against that, friction 3 with capacitance 3: {100 * min(rms):.2f} to "
        f"{100 * max(rms):.2f} %.",
        "",
        "### The time domain, through pam.fmu",
        "",
        f"The same configurations run by {engine} "
        "(`pam.acoustics.tube_response.sine_run`): the sine valve pressure of eq. 30 between "
        "`p_A` = p_m − delta and `p_supply` = p_m + delta, `p_init` = p_m (pS = p_m − delta "
        "cos 2 pi n t, from rest), `n` the frequency, rtol 1e-8, 64 communication points a "
        "period; windows of W ≥ 4 periods (and ≥ 0.05 s) until two in a row agree to 1e-4; "
        "the fundamental of p2 and of p12 by least squares (with a mean and a linear drift) "
        "over the last window; against the small-signal ratio of the same parameters (same "
        "N). Re: the largest Reynolds number of the tube's first segment, "
        "rho |v| D/mu, over that window.",
        "",
        *tables["checks"],
        "",
        f"While the flow stays laminar (Re < 2300, {len(linear)} runs) the FMU and the "
        f"linearisation agree to {100 * _max_abs([c['amplitude_error'] for c in linear]):.4f}"
        f" % in amplitude and {_max_abs([c['phase_error_deg'] for c in linear]):.4f} deg in "
        f"phase; the {len(small)} spot checks at delta = {SMALL:g} p_m, at half the first "
        "peak's frequency and at the three peaks, to "
        f"{100 * _max_abs([c['amplitude_error'] for c in small]):.4f} %: the FMU computes "
        "what the linearisation says.",
        "",
        "**Nonlinearity.** Above Re 2300 the core's friction laws switch to their "
        "turbulent branches (the quasi-steady lambda blended to Blasius' by Re 4000, the "
        "unsteady shear to Vardy and Brown's), and the resonance is damped: G11 at its "
        f"first peak (Wo {onset['wo']:.0f}) agrees to {100 * onset['linear_error']:.3f} % "
        f"up to Re {onset['linear_re']:.0f}, then loses "
        + ", ".join(f"{-100 * e:.0f} % at Re {r:.0f} (delta {d:g} p_m)"
                    for e, r, d in onset["beyond"])
        + ". The switch looks at the instantaneous Reynolds number of the mean velocity, "
        "the steady-flow criterion. Oscillating pipe flow at large Wo stays laminar up to "
        "a Stokes-layer Reynolds number U delta_s/nu, delta_s = sqrt(2 nu/omega), of some "
        "hundreds (Merkli and Thomann, J. Fluid Mech. 68 (1975) 567), and U delta_s/nu "
        f"is only {onset['stokes']:.0f} where G11 first loses amplitude: the core turns an "
        "oscillating flow turbulent far earlier than such experiments do. That does not "
        "touch the small-signal comparison, which is at rest, but it sets how small a "
        "signal must be to be one, and it damps the FMU's resonances at moderate "
        "amplitudes.",
        "",
        "Regenerate: `.venv/bin/python scripts/make_bergh_tijdeman.py` (`--render-only` "
        "re-renders from results.json, `--checks-only` redoes the time-domain runs).",
    ]
