"""Measures docs/validation.md, section 10: the C core's small-signal response of a tube
ending in a volume against Bergh and Tijdeman's analytic one, over geometries spanning
shear wave numbers of about 1 to 60 at the resonances and volume ratios from near zero
to several, and the same ratio in the time domain through pam.fmu. Writes the CSV of
every response into docs/figures/bergh_tijdeman/ and returns what results.json holds.

What each comparison isolates (the errors multiply: core/exact = core/kernels x
kernels/exact):
- "full": the core (friction 3, capacitance 3) against the exact laminar tube ending in
  a conducting volume of the bladder's radius, at N = 32 ... 256;
- "quasi": the quasi-steady options (friction 1/2, capacitance 1/2) against the same;
- "kernels": Bergh and Tijdeman with the core's fitted sums of exponentials
  (c_src/pam/pam_kernels.c) in place of the exact functions, against the exact: the kernels'
  own error, no discretisation;
- "grid": the core against that kernel formula: discretisation alone;
- "end caps": the exact formula with a closed cylinder (its end caps conducting too)
  against the long cylinder the core models: what the volume's shape adds.
"""

from __future__ import annotations

import datetime
import json
import platform
import time
from collections.abc import Mapping

import numpy as np

from pam.acoustics import bergh_tijdeman as bt
from pam.acoustics import laminar_tube as ta
from pam.acoustics import small_signal as ss
from pam.acoustics import tube_response as tr
from pam.studies import write_columns
from tools import kernels
from tools.docs.bergh_tijdeman.settings import (
    CHECKS,
    ENGINE,
    GEOMETRIES,
    N_LIST,
    N_USED,
    NONLINEAR,
    OUT,
    QUASI,
    RESULTS,
    SMALL,
)


def geometry(name: str) -> tuple[tr.Geometry, float]:
    length, d_mm, ratio, p_mean = GEOMETRIES[name]
    tube = np.pi * (0.5e-3 * d_mm) ** 2 * length
    return tr.Geometry(length, 1e-3 * d_mm, ratio * tube), p_mean


def kernel_physics() -> dict[str, bt.Transfer]:
    """The core's kernels as Bergh and Tijdeman's transfer functions."""
    fitted = kernels.parse(kernels.OUTPUT.read_text())
    wz, nz = fitted["PAM_KERNEL_ZIELKE"]
    wt, nt = fitted["PAM_KERNEL_THERMAL"]

    def impedance(s: np.ndarray) -> np.ndarray:
        return ta.impedance_from_weighting(ta.exp_sum_laplace(wz, nz, s), s)

    def thermal(s: np.ndarray) -> np.ndarray:
        return ta.relaxation_sum(wt, nt, s)

    return {"impedance": impedance, "thermal": thermal}


def metrics(result: tr.Result) -> dict:
    return {"rms": result.rms, "worst": float(result.error[np.argmax(np.abs(result.error))]),
            "extra_peaks": result.extra_peaks,
            "peaks": [{"freq": p.reference.freq, "amplitude": p.reference.amplitude,
                       "wo": p.wo, "amplitude_error": p.amplitude,
                       "frequency_error": p.frequency} for p in result.peaks]}


def _nan_free(value: object) -> object:
    """JSON has no NaN: None stands for a missing peak."""
    if isinstance(value, float) and not np.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _nan_free(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_nan_free(v) for v in value]
    return value


def measure_geometry(name: str, physics: Mapping[str, bt.Transfer]) -> dict:
    geo, p_mean = geometry(name)
    base = {"p_init": p_mean}
    values = tr.parameters(geo, base | {"N_L": N_USED})
    freq = tr.band(geo, values)
    g = tr.gas(values)
    lossless = tr.lossless_resonances(geo, g.sound_speed)
    out: dict = {"L": geo.length, "D": geo.diameter, "ratio": geo.ratio, "p_mean": p_mean,
                 "volume": geo.volume, "D0": values["D0"], "lossless": lossless.tolist(),
                 "wo_lossless": bt.shear_wave_number(lossless, geo.radius, g).tolist(),
                 "band": [float(freq[0]), float(freq[-1])], "full": {}, "quasi": {}}
    exact = tr.exact(values)
    columns = {"freq_Hz": freq, "exact_abs": np.abs(exact(freq))}
    for n in N_LIST:
        began = time.perf_counter()
        result = tr.compare(tr.parameters(geo, base | {"N_L": n}), freq, exact)
        out["full"][str(n)] = metrics(result) | {"wall_s": time.perf_counter() - began}
        columns[f"core_N{n}_abs"] = np.abs(result.model)
        if n == N_USED:
            core = ss.bladder_over_inlet(values)
    for friction, capacitance in QUASI:
        v = tr.parameters(geo, base | {"N_L": N_USED, "friction": friction,
                                       "capacitance": capacitance})
        result = tr.compare(v, freq, exact)
        out["quasi"][f"{friction}{capacitance}"] = metrics(result)
        columns[f"core_f{friction}c{capacitance}_abs"] = np.abs(result.model)
    kernels = tr.analytic(values, "conducting", **physics)
    out["kernels"] = metrics(tr.compare(values, freq, exact, model=kernels))
    out["grid"] = metrics(tr.compare(values, freq, kernels, model=core))
    # a closed cylinder as long as it is wide: aspect L0/R0 = 2
    caps = tr.analytic(values, "conducting", volume_thermal=bt.closed_cylinder(
        values["L0"] / (0.5 * values["D0"])))
    out["end_caps"] = metrics(tr.compare(values, freq, exact, model=caps))
    columns["kernels_abs"] = np.abs(kernels(freq))
    columns["end_caps_abs"] = np.abs(caps(freq))
    write_columns(OUT / f"{name}.csv", columns, fmt="%.10g")
    print(f"{name}: full N={N_USED} rms {out['full'][str(N_USED)]['rms']:.4f}", flush=True)
    return out


def spot_checks(geometries: Mapping[str, dict]) -> list[dict]:
    """The time-domain ratio through the engine against the small-signal one of the
    same parameters (same N)."""
    rows = []

    def peaks(name: str) -> list[float]:
        return [p["freq"] for p in geometries[name]["full"][str(N_USED)]["peaks"]]

    plan = [(name, n, [0.5 * peaks(name)[0], *peaks(name)], [SMALL]) for name, n in CHECKS]
    plan += [(name, n, peaks(name)[:1], list(deltas)) for name, n, deltas in NONLINEAR]
    for name, n, freqs, deltas in plan:
        geo, p_mean = geometry(name)
        values = tr.parameters(geo, {"p_init": p_mean, "N_L": n})
        h = ss.bladder_over_inlet(values)(np.array(freqs))
        for f, expected in zip(freqs, h, strict=True):
            for delta in deltas:
                began = time.perf_counter()
                run = tr.sine_run(values, f, delta * p_mean, engine=ENGINE)
                rows.append({"geometry": name, "N": n, "freq": f, "delta": delta,
                             "small_signal_abs": abs(expected),
                             "time_abs": abs(run.ratio),
                             "amplitude_error": abs(run.ratio) / abs(expected) - 1,
                             "phase_error_deg": float(np.degrees(np.angle(run.ratio
                                                                          / expected))),
                             "periods": run.periods, "settled": run.settled,
                             "reynolds": run.speed * geo.diameter * tr.gas(values).density
                             / tr.gas(values).mu,
                             "change": run.change, "wall_s": time.perf_counter() - began})
                print(f"check {name} {f:.1f} Hz delta {delta:g}: "
                      f"{rows[-1]['amplitude_error']:+.2e}", flush=True)
    return rows


def run() -> dict:
    """Every response and check: what results.json holds."""
    began = time.perf_counter()
    physics = kernel_physics()
    geometries = {name: measure_geometry(name, physics) for name in GEOMETRIES}
    data = {"when": datetime.datetime.now(datetime.timezone.utc).isoformat(
        timespec="seconds"), "machine": f"{platform.machine()}",
        "n_used": N_USED, "engine": ENGINE, "geometries": geometries}
    data["seconds"] = time.perf_counter() - began
    return checks(data)


def checks(data: dict) -> dict:
    """`data` with its time-domain checks made again."""
    began = time.perf_counter()
    data["checks"] = spot_checks(data["geometries"])
    data["check_seconds"] = time.perf_counter() - began
    return data


def save(data: dict) -> None:
    RESULTS.write_text(json.dumps(_nan_free(data), indent=1))
