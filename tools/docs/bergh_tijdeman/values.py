"""The tables of docs/validation.md, section 10, as rows of cells, from results.json:
the geometries, the results against the targets, the convergence in N, the quasi-steady
options, the decomposition of the error and the time-domain checks."""

from __future__ import annotations

import math

TARGET_RMS, TARGET_AMPLITUDE, TARGET_FREQUENCY = 0.05, 0.03, 0.01
OPTIONS = {"11": "friction 1, capacitance 1", "12": "friction 1, capacitance 2",
           "21": "friction 2, capacitance 1", "22": "friction 2, capacitance 2"}


def pct(x: float | None, digits: int = 2) -> str:
    if x is None or not math.isfinite(x):
        return "—"
    if abs(x) >= 10:  # an undamped resonance: the grid, not the model, sets the number
        return f"{'+' if x > 0 else '-'}>1000 %"
    return f"{100 * x:+.{digits}f} %"


def worst(m: dict, field: str) -> float | None:
    """The largest error of `field` over the matched peaks, signed; None if none."""
    values = [p[field] for p in m["peaks"] if p[field] is not None]
    return max(values, key=abs) if values else None


def meets(m: dict) -> bool:
    amplitude, frequency = worst(m, "amplitude_error"), worst(m, "frequency_error")
    missing = any(p["amplitude_error"] is None for p in m["peaks"])
    return (m["rms"] <= TARGET_RMS and not missing and m["extra_peaks"] == 0
            and (amplitude is None or abs(amplitude) <= TARGET_AMPLITUDE)
            and (frequency is None or abs(frequency) <= TARGET_FREQUENCY))


def _peaks_cells(m: dict) -> list[str | None]:
    """The amplitude and frequency errors of the first three peaks; None: no peak."""
    return [f"{pct(p['amplitude_error'])}, {pct(p['frequency_error'])}" if p else None
            for p in (m["peaks"] + [None] * 3)[:3]]


def geometry_rows(data: dict) -> list[dict]:
    rows = []
    for name, g in data["geometries"].items():
        peaks = g["full"][str(data["n_used"])]["peaks"]
        rows.append({"name": name, "L": f"{g['L']:g}", "D": f"{1e3 * g['D']:g}",
                     "ratio": f"{g['ratio']:g}", "p_mean": f"{g['p_mean'] / 1e5:g}",
                     "lossless": ", ".join(f"{f:.1f}" for f in g["lossless"]),
                     "wo_lossless": ", ".join(f"{w:.1f}" for w in g["wo_lossless"]),
                     "peaks": ", ".join(f"{p['freq']:.1f}" for p in peaks),
                     "wo_peaks": ", ".join(f"{p['wo']:.1f}" for p in peaks),
                     "band": (f"{g['band'][0]:.2g}", f"{g['band'][1]:.0f}")})
    return rows


def result_rows(data: dict) -> list[dict]:
    """Friction 3, capacitance 3 at the N used: rms, the three peaks' errors, targets."""
    rows = []
    for name, g in data["geometries"].items():
        m = g["full"][str(data["n_used"])]
        rows.append({"name": name, "rms": f"{100 * m['rms']:.2f}", "peaks": _peaks_cells(m),
                     "met": meets(m), "extra": m["extra_peaks"]})
    return rows


def _largest_change(a: dict, b: dict, field: str) -> float | None:
    return max((abs(q[field] - p[field]) for p, q in zip(a["peaks"], b["peaks"], strict=True)
                if p[field] is not None and q[field] is not None), default=None)


def convergence_rows(data: dict) -> tuple[list[str], list[dict]]:
    """The segment counts, and per geometry: the rms at each, the largest change of a
    peak error between the last two (None without peaks), the wall times."""
    n_list = list(next(iter(data["geometries"].values()))["full"])
    rows = []
    for name, g in data["geometries"].items():
        a, b = g["full"][n_list[-2]], g["full"][n_list[-1]]
        d_amp = _largest_change(a, b, "amplitude_error")
        d_freq = _largest_change(a, b, "frequency_error")
        rows.append({"name": name, "rms": [f"{100 * g['full'][n]['rms']:.2f}" for n in n_list],
                     "change": None if d_amp is None else
                     (f"{100 * d_amp:.3f}", f"{100 * d_freq:.3f}"),
                     "wall": ", ".join(f"{g['full'][n]['wall_s']:.1f}" for n in n_list)})
    return n_list, rows


def quasi_rows(data: dict) -> list[dict]:
    """Per geometry and option: the rms (None beyond 1000 %), the worst peak errors and
    whether the targets are met."""
    rows = []
    for name, g in data["geometries"].items():
        cells = []
        for key in OPTIONS:
            m = g["quasi"][key]
            cells.append({"rms": f"{100 * m['rms']:.0f}" if m["rms"] < 10 else None,
                          "amplitude": pct(worst(m, "amplitude_error"), 0),
                          "frequency": pct(worst(m, "frequency_error"), 1), "met": meets(m)})
        rows.append({"name": name, "cells": cells})
    return rows


def decomposition_rows(data: dict) -> list[dict]:
    return [{"name": name, "cells": [
        {"rms": f"{100 * g[k]['rms']:.2f}", "amplitude": pct(worst(g[k], "amplitude_error")),
         "frequency": pct(worst(g[k], "frequency_error"))}
        for k in ("kernels", "grid", "end_caps")]} for name, g in data["geometries"].items()]


def stokes_reynolds(check: dict, data: dict) -> float:
    """U delta_s/nu, delta_s = sqrt(2 nu/omega), of a check's largest velocity: Re
    delta_s/D."""
    g = data["geometries"][check["geometry"]]
    nu = 1.81e-5 * 287.0 * 293.0 / g["p_mean"]  # the FMU's mu, R, T_S
    return check["reynolds"] * math.sqrt(2 * nu / (2 * math.pi * check["freq"])) / g["D"]


def check_rows(data: dict) -> list[dict]:
    return [{"c": c, "stokes": f"{stokes_reynolds(c, data):.0f}",
             "amplitude": f"{100 * c['amplitude_error']:+.4f}"} for c in data["checks"]]
