"""The values the prose of docs/validation.md, section 10, shows around its tables, all
from results.json: the ranges over the geometries, the worst cases of each comparison,
and the onset of nonlinearity in the time domain."""

from __future__ import annotations

from tools.docs.bergh_tijdeman.settings import SMALL
from tools.docs.bergh_tijdeman.values import OPTIONS, meets, stokes_reynolds, worst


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


def _full(data: dict) -> dict:
    """Friction 3, capacitance 3 at the N used: the ranges, and which geometries meet."""
    geo, n = data["geometries"], str(data["n_used"])
    full = {name: g["full"][n] for name, g in geo.items()}
    rms = [m["rms"] for m in full.values()]
    sharp = [name for name, m in full.items() if m["rms"] > 0.01]
    return {"rms": (min(rms), max(rms)), "all_met": all(meets(m) for m in full.values()),
            "amplitude": _max_abs([e for m in full.values()
                                   for e in _peak_errors(m, "amplitude_error")]),
            "frequency": _max_abs([e for m in full.values()
                                   for e in _peak_errors(m, "frequency_error")]),
            "overdamped": [name for name, m in full.items() if not m["peaks"]],
            "coarse": [name for name, g in geo.items() if not meets(g["full"]["32"])],
            "sharp": sharp, "gains": [g["full"][n]["peaks"][0]["amplitude"]
                                      for name, g in geo.items() if name in sharp]}


def _left(data: dict, overdamped: list[str]) -> dict:
    """What is left: the grid's share, the kernels' frequency shifts, the end caps."""
    geo = data["geometries"]
    grid_worst = max(geo, key=lambda name: geo[name]["grid"]["rms"])
    kernel_freq = [e for g in geo.values()
                   for e in _peak_errors(g["kernels"], "frequency_error") if e is not None]
    shift = [p["frequency_error"] for g in geo.values() for p in g["kernels"]["peaks"]
             if p["wo"] > 4]
    caps = {name: g["end_caps"] for name, g in geo.items()}
    caps_amp = max(caps, key=lambda k: abs(worst(caps[k], "amplitude_error") or 0))
    caps_freq = max(caps, key=lambda k: abs(worst(caps[k], "frequency_error") or 0))
    return {"grid_worst": grid_worst, "grid_rms": geo[grid_worst]["grid"]["rms"],
            "grid_rms_peaked": max(g["grid"]["rms"] for name, g in geo.items()
                                   if name not in overdamped),
            "kernel_lowest": min(kernel_freq), "shift": (min(shift), max(shift)),
            "caps_amp": (caps_amp, worst(caps[caps_amp], "amplitude_error")),
            "caps_freq": (caps_freq, worst(caps[caps_freq], "frequency_error"))}


def _quasi(data: dict) -> dict:
    geo = data["geometries"].values()
    q21 = [g["quasi"]["21"]["rms"] for g in geo]
    q22 = [g["quasi"]["22"]["rms"] for g in geo]
    q_freq = [p["frequency_error"] for g in geo for k in ("21", "22")
              for p in g["quasi"][k]["peaks"] if p["frequency_error"] is not None]
    q_amp = [p["amplitude_error"] for g in geo for k in ("21", "22")
             for p in g["quasi"][k]["peaks"] if p["amplitude_error"] is not None]
    return {"rms21": (min(q21), max(q21)), "rms22": (min(q22), max(q22)),
            "frequency": (min(q_freq), max(q_freq)), "amplitude": max(q_amp),
            "met": [f"{name} {OPTIONS[k]}" for name, g in data["geometries"].items()
                    for k, m in g["quasi"].items() if meets(m)]}


def _time_domain(data: dict) -> dict:
    small = [c for c in data["checks"] if c["delta"] == SMALL]
    linear = [c for c in data["checks"] if c["reynolds"] < 2300]
    return {"small": SMALL, "small_count": len(small), "linear_count": len(linear),
            "small_error": _max_abs([c["amplitude_error"] for c in small]),
            "linear_error": _max_abs([c["amplitude_error"] for c in linear]),
            "linear_phase": _max_abs([c["phase_error_deg"] for c in linear]),
            "onset": nonlinear(data, "G11")}


def words(data: dict) -> dict:
    """Every value the prose shows."""
    geo = data["geometries"].values()
    full = _full(data)
    return {"n": str(data["n_used"]), "when": data["when"],
            "minutes": data["seconds"] / 60, "check_minutes": data["check_seconds"] / 60,
            "wo": (min(w for g in geo for w in g["wo_lossless"]),
                   max(w for g in geo for w in g["wo_lossless"])),
            "ratios": (min(g["ratio"] for g in geo), max(g["ratio"] for g in geo)),
            "full": full, "left": _left(data, full["overdamped"]), "quasi": _quasi(data),
            "time": _time_domain(data), "fmu": data["engine"] == "fmu"}
