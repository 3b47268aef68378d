"""A fit's record (fit.json) and its table for the terminal.

fit.json holds what `pam scan --uncertainty` needs to draw parameter sets (the
estimates, the covariance of the identifiable ones, the fixed settings of the model)
and what a reader needs to judge the fit. Numbers that have no meaning are null: the
error bar and correlations of a parameter the data cannot determine.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path

from pam.calibration.fit import Fit

Z95 = 1.959963984540054  # the normal distribution's two-sided 95 % point
FORMAT = 1  # fit.json's layout; a reader refuses another


def _number(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def record(result: Fit, *, loop: bool, base: Mapping[str, float], data: str,
           window: tuple[float, float] | None, rtol: float) -> dict[str, object]:
    names = [f.name for f in result.free]
    unc, sol = result.uncertainty, result.solution
    ident = dict(zip(names, unc.identifiable, strict=True))
    return {
        "format": FORMAT,
        "estimates": result.estimates,
        "stderr": {n: _number(s) if ident[n] else None
                   for n, s in zip(names, unc.stderr, strict=True)},
        "correlation": [[_number(c) for c in row] for row in unc.correlation],
        "residual_rms": result.residual_rms,
        "cost": sol.cost,
        "nfev": sol.nfev,
        "converged": sol.converged,
        "identifiable": ident,
        # what the record means, for a reader and for the uncertainty scans
        "names": names,
        "covariance": [[_number(c) for c in row] for row in unc.covariance],
        "at_bound": dict(zip(names, sol.at_bound, strict=True)),
        "bounds": {f.name: [_number(f.lo), _number(f.hi)] for f in result.free},
        "kinds": {f.name: f.kind for f in result.free},
        "weights": result.weights,
        "sigma": unc.sigma,
        "samples": int(result.samples.size),
        "loop": loop,
        "set": dict(base),
        "data": data,
        "window": list(window) if window else None,
        "rtol": rtol,
        "message": sol.message,
    }


def write_json(path: Path, entry: Mapping[str, object]) -> None:
    path.write_text(json.dumps(entry, indent=1, allow_nan=False) + "\n")


def table(result: Fit) -> str:
    """The printed table: each estimate with its standard error and 95 % interval."""
    lines = [f"{'parameter':<14} {'estimate':>14} {'stderr':>12} {'95 % interval':>31}  note"]
    unc = result.uncertainty
    for f, value, se, ok, bound in zip(result.free, result.solution.x, unc.stderr,
                                       unc.identifiable, result.solution.at_bound,
                                       strict=True):
        if ok:
            interval = f"{value - Z95 * se:.6g} .. {value + Z95 * se:.6g}"
            note = "at a bound: the interval is not reliable" if bound else ""
            lines.append(f"{f.name:<14} {value:>14.7g} {se:>12.3g} {interval:>31}  {note}")
        else:
            lines.append(f"{f.name:<14} {value:>14.7g} {'-':>12} {'-':>31}  not identifiable: "
                         "the data cannot determine it apart from the others")
    for ch, rms in result.residual_rms.items():
        lines.append(f"residual RMS {ch}: {rms:.4g}")
    sol = result.solution
    lines.append(f"cost {sol.cost:.6g}, {sol.nfev} evaluations, "
                 f"{'converged' if sol.converged else 'NOT converged'}: {sol.message}")
    return "\n".join(lines)
