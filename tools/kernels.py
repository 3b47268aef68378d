"""Fit the three kernels of c_src/pam/pam_kernels.h as sums of exponentials and write
c_src/pam/pam_kernels.c.

Each kernel is fitted, for M = 1, 2, ... terms, to the exact laminar result of
pam.acoustics.laminar_tube, and the smallest M that meets TARGET in both error measures
over the band is kept. ZIELKE and STOKES are fitted together, with one set of rates and
weights of their own, because the C core (pam_wall.c) keeps a segment's shear states
when its flow turns turbulent: it blends the weights and raises the shared rates by
1/C*; their M is the smallest at which both meet the target.

- PAM_KERNEL_ZIELKE, W(tau) ~ sum w_k exp(-n_k tau): the momentum impedance
  Z = -dp/dx/(rho s U) = 1 + 8/s~ + 4 W~(s~) (Zielke, 1968) over Wo in [0.3, 100].
- PAM_KERNEL_STOKES, 1/(2 sqrt(pi tau)) ~ sum w_k exp(-n_k tau): where it is used, in
  Vardy and Brown's (2003) turbulent W~ = 1/(2 sqrt(s~ + 1/C*)), i.e. at s~ + 1/C* for
  Wo in [0.3, 100] and Re in [2e3, 1e8]; it is not meant for the laminar s~ itself.
- PAM_KERNEL_THERMAL, H(s~) ~ sum w_k s~/(s~ + n_k), sum w_k = 1 exactly: the
  polytropic exponent 1/n = 1 - ((k-1)/k) H for air (k = 1.4) over the thermal number
  Wo_t = sqrt(Pr) Wo in [0.25, 100] (Wo in [0.3, 100] for any Pr in [0.7, 1]).

Error measures, the maximum over the band of: the relative error of the complex
quantity (Z, n, W~), which sets the wave speed and attenuation together; and the
relative error of its dissipative part alone (Im Z, Im 1/n, Im W~), which sets the
damping of a resonance and which the first measure dilutes where the reactive part
dominates (e.g. Im Z is 1.4 % of |Z| at Wo = 100).

All weights and rates are kept positive (fitted as logarithms, the thermal weights as a
softmax): every term is then a passive relaxation, which dissipates energy at every
frequency; passivity() checks that on a grid far wider than the band.

The fit is deterministic (fixed grids and starts, no random numbers, one BLAS thread,
every weight and rate rounded to SIGNIFICANT digits, see _rounded): running it again
writes the same file.

    .venv/bin/python -m tools.kernels [--output PATH]
"""

from __future__ import annotations

import os

# One BLAS thread: the matrices are small, threads only slow the fit down, and the
# last bits of LAPACK's results depend on how many there are.
for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_variable] = "1"

import argparse  # noqa: E402 (after the thread settings, which numpy reads once)
import math  # noqa: E402
import re  # noqa: E402
import sys  # noqa: E402
from collections.abc import Callable  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from scipy import optimize  # noqa: E402

from pam.acoustics import laminar_tube as ta  # noqa: E402
from tools import REPO  # noqa: E402

OUTPUT = REPO / "c_src" / "pam" / "pam_kernels.c"
TARGET = 0.01  # maximum relative error of both measures over the band
MAX_TERMS = 16  # PAM_KERNEL_MAX_TERMS
# Terms fitted beyond the chosen count. None: those fits are not reproducible across
# BLAS kernels (7 Zielke terms: max error 8.9e-4 with OpenBLAS's SkylakeX kernels,
# 1.7e-3 with its Haswell ones; the minimax lands in another local minimum), so the
# file would depend on the CPU that wrote it. The counts up to the chosen one agree.
EXTRA_ROWS = 0
WO_BAND = (0.3, 100.0)
WO_THERMAL = (0.25, 100.0)
RE_BAND = (2e3, 1e8)
K_AIR = 1.4
FIT_POINTS, CHECK_POINTS = 240, 2000
C_COLUMNS = 100  # .clang-format's ColumnLimit
SIGNIFICANT = 6  # digits kept of each weight and rate (see _rounded)
LOG_RATE, LOG_WEIGHT = (-4.0, 16.0), (-30.0, 8.0)  # bounds keep the optimiser finite


@dataclass(frozen=True)
class Problem:
    """One kernel: the exact complex quantity q(s~) on sample points, the kernel's
    model of it, and its dissipative part."""

    name: str
    quantity: str  # what q is, for the report
    model: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]  # (w, n, s) -> q
    exact: Callable[[np.ndarray], np.ndarray]
    loss: Callable[[np.ndarray], np.ndarray]  # dissipative part of q
    points: Callable[[int], np.ndarray]  # the band sampled with about `count` points
    rate_span: tuple[float, float]  # where the first guesses of the rates are spread
    unit_sum: bool = False


def _axis(band: tuple[float, float], count: int) -> np.ndarray:
    return ta.frequency_variable(np.geomspace(*band, count))


def _turbulent(count: int) -> np.ndarray:
    shifts = 1.0 / ta.vardy_brown_cstar(np.geomspace(*RE_BAND, 11))
    return (shifts[:, None] + _axis(WO_BAND, max(count // 8, 16))[None, :]).ravel()


def _friction(w: np.ndarray, n: np.ndarray, s: np.ndarray) -> np.ndarray:
    return ta.impedance_from_weighting(ta.exp_sum_laplace(w, n, s), s)


def _compliance(w: np.ndarray, n: np.ndarray, s: np.ndarray) -> np.ndarray:
    return 1.0 / ta.polytropic_from_h(ta.relaxation_sum(w, n, s), K_AIR)


PROBLEMS = (
    Problem("PAM_KERNEL_ZIELKE", "Z", _friction, ta.impedance, np.imag,
            lambda c: _axis(WO_BAND, c), (20.0, 3e4)),
    Problem("PAM_KERNEL_STOKES", "W~", ta.exp_sum_laplace, ta.stokes_laplace, np.imag,
            _turbulent, (10.0, 1e6)),
    # fitted on 1/n, the compliance, whose relative error is that of n
    Problem("PAM_KERNEL_THERMAL", "n", _compliance,
            lambda s: 1.0 / ta.polytropic_from_h(ta.thermal_h(s), K_AIR), np.imag,
            lambda c: _axis(WO_THERMAL, c), (3.0, 3e4), unit_sum=True),
)


# ZIELKE and STOKES share their rates: the C core keeps a segment's shear states when
# its flow turns turbulent and only blends the weights (and raises the rates by 1/C*).
GROUPS = ((PROBLEMS[0], PROBLEMS[1]), (PROBLEMS[2],))
Group = tuple[Problem, ...]
Samples = list[tuple[np.ndarray, np.ndarray]]  # (s, exact q) of each problem of a group


@dataclass(frozen=True)
class Fit:
    weights: np.ndarray
    rates: np.ndarray
    error: float  # relative error of q, max over the band
    loss_error: float  # relative error of its dissipative part


def _weights(problem: Problem, logw: np.ndarray) -> np.ndarray:
    if problem.unit_sum:
        e = np.exp(logw - logw.max())
        return e / e.sum()
    return np.exp(logw)


def _unpack(group: Group, x: np.ndarray) -> tuple[np.ndarray, list[np.ndarray]]:
    """x = [log rates, log weights of each problem]: (rates, weights of each)."""
    m = x.size // (1 + len(group))
    return np.exp(x[:m]), [_weights(p, x[m * (i + 1):m * (i + 2)]) for i, p in enumerate(group)]


def _errors(problem: Problem, weights: np.ndarray, rates: np.ndarray, s: np.ndarray,
            q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """dq/|q| (complex) and d loss/|loss| on the points s."""
    dq = problem.model(weights, rates, s) - q
    return dq / np.abs(q), problem.loss(dq) / np.abs(problem.loss(q))


def _components(group: Group, x: np.ndarray, samples: Samples) -> np.ndarray:
    """Signed errors of every problem: Re and Im of dq/|q|, and d loss/|loss|."""
    rates, weights = _unpack(group, x)
    parts = []
    for problem, w, (s, q) in zip(group, weights, samples, strict=True):
        e, loss = _errors(problem, w, rates, s, q)
        parts += [e.real, e.imag, loss]
    return np.concatenate(parts)


def _squared(group: Group, x: np.ndarray, samples: Samples) -> np.ndarray:
    rates, weights = _unpack(group, x)
    parts = []
    for problem, w, (s, q) in zip(group, weights, samples, strict=True):
        e, loss = _errors(problem, w, rates, s, q)
        parts += [np.abs(e) ** 2, loss**2]
    return np.concatenate(parts)


def measure(problem: Problem, weights: np.ndarray, rates: np.ndarray,
            count: int = CHECK_POINTS) -> tuple[float, float]:
    """(relative error of q, of its dissipative part), max over the band."""
    s = problem.points(count)
    e, loss = _errors(problem, weights, rates, s, problem.exact(s))
    return float(np.max(np.abs(e))), float(np.max(np.abs(loss)))


def _first_weights(problem: Problem, rates: np.ndarray, s: np.ndarray,
                   q: np.ndarray) -> np.ndarray:
    """Non-negative least squares of the complex relative error at fixed rates (the
    kernel is affine in its weights)."""
    terms = rates.size
    eye = np.eye(terms)
    base = problem.model(np.zeros(terms), rates, s)
    cols = np.stack([problem.model(eye[k], rates, s) - base for k in range(terms)], axis=1)
    cols, rhs = cols / np.abs(q)[:, None], (q - base) / np.abs(q)
    a, b = np.vstack([cols.real, cols.imag]), np.concatenate([rhs.real, rhs.imag])
    if problem.unit_sum:  # a heavy row holds the sum near 1; the softmax makes it exact
        a, b = np.vstack([a, np.full(terms, 10.0)]), np.append(b, 10.0)
    weights = optimize.nnls(a, b)[0]
    return np.maximum(weights, 1e-6 * max(weights.max(), 1e-3))  # the log needs > 0


def _first_guess(group: Group, terms: int, samples: Samples) -> np.ndarray:
    """Rates spread evenly in log over the group's rate spans, weights by NNLS."""
    lo = min(p.rate_span[0] for p in group)
    hi = max(p.rate_span[1] for p in group)
    rates = np.geomspace(lo, hi, terms)
    logw = [np.log(_first_weights(p, rates, s, q)) for p, (s, q) in zip(group, samples,
                                                                        strict=True)]
    return np.concatenate([np.log(rates), *logw])


def _bounds(group: Group, terms: int) -> list[tuple[float, float]]:
    return [LOG_RATE] * terms + [LOG_WEIGHT] * (terms * len(group))


def _minimax(group: Group, x0: np.ndarray, samples: Samples) -> np.ndarray:
    """Minimise the largest error (the target is a maximum), from the least-squares
    optimum: t -> min subject to t^2 >= every squared error."""
    t0 = math.sqrt(float(_squared(group, x0, samples).max()))
    bounds = _bounds(group, x0.size // (1 + len(group))) + [(0.0, None)]
    res = optimize.minimize(
        lambda z: z[-1], np.append(x0, t0), method="SLSQP", bounds=bounds,
        constraints=[{"type": "ineq",
                      "fun": lambda z: z[-1] ** 2 - _squared(group, z[:-1], samples)}],
        options={"maxiter": 400, "ftol": 1e-12})
    x = res.x[:-1]
    better = _squared(group, x, samples).max() < _squared(group, x0, samples).max()
    return x if better else x0


def fit(group: Group, terms: int) -> list[Fit]:
    """The fit of `terms` shared rates: one Fit per problem of the group."""
    samples = [(s, p.exact(s)) for p in group for s in [p.points(FIT_POINTS)]]
    lo, hi = np.array(_bounds(group, terms)).T
    x = np.clip(_first_guess(group, terms, samples), lo, hi)
    x = optimize.least_squares(lambda z: _components(group, z, samples), x, bounds=(lo, hi),
                               xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=4000).x
    rates, weights = _unpack(group, _minimax(group, x, samples))
    order = np.argsort(rates, kind="stable")
    rates = _rounded(rates[order])
    fits = []
    for problem, w in zip(group, weights, strict=True):
        w = _exact_sum(problem, _rounded(w[order]))
        fits.append(Fit(w, rates, *measure(problem, w, rates)))
    return fits


def _rounded(values: np.ndarray) -> np.ndarray:
    """values to SIGNIFICANT digits: the optimiser stops within about 1e-10 of its
    optimum, and how far depends on the last bits of its arithmetic; rounding well above
    that makes the written file the same from run to run and machine to machine (unless
    a value falls within 1e-10 of a rounding boundary), at no cost in accuracy."""
    return np.array([float(f"{v:.{SIGNIFICANT}g}") for v in values])


def _exact_sum(problem: Problem, weights: np.ndarray) -> np.ndarray:
    """The thermal weights adjusted so that their sum, added in order as the C code
    does, is exactly 1.0 (the largest absorbs the rounding)."""
    if not problem.unit_sum:
        return weights
    w = weights.copy()
    big = int(np.argmax(w))
    for _ in range(8):
        total = 0.0
        for v in w:
            total += float(v)
        if total == 1.0:
            break
        w[big] += 1.0 - total
    return w


def fit_all() -> list[tuple[Problem, list[Fit], int]]:
    """For each kernel: the fits of 1, 2, ... terms up to EXTRA_ROWS past the first count
    at which every kernel of its group meets TARGET, and that count."""
    out = []
    for group in GROUPS:
        rows: list[list[Fit]] = []
        chosen = 0
        for terms in range(1, MAX_TERMS + 1):
            rows.append(fit(group, terms))
            if not chosen and all(max(f.error, f.loss_error) <= TARGET for f in rows[-1]):
                chosen = terms
            if chosen and terms >= min(chosen + EXTRA_ROWS, MAX_TERMS):
                break
        if not chosen:
            names = ", ".join(p.name for p in group)
            raise RuntimeError(f"{names}: {MAX_TERMS} terms do not reach {TARGET}")
        out += [(p, [row[i] for row in rows], chosen) for i, p in enumerate(group)]
    return out


def passivity(problem: Problem, weights: np.ndarray, rates: np.ndarray) -> float:
    """The least dissipation of the kernel's memory part over Omega in [1e-6, 1e10]
    (s~ = i Omega; for STOKES at every Vardy-Brown shift): min of -Im W~ (friction,
    whose power is -omega Im Z) or Im H (heat, the gas compliance's loss). >= 0 is
    passive; a negative value is a frequency at which the kernel would feed energy."""
    s = ta.frequency_variable(np.geomspace(1e-3, 1e5, 4001))
    if problem.name == "PAM_KERNEL_THERMAL":
        return float(np.min(ta.relaxation_sum(weights, rates, s).imag))
    if problem.name == "PAM_KERNEL_STOKES":
        shifts = np.concatenate([[0.0], 1.0 / ta.vardy_brown_cstar(np.geomspace(*RE_BAND, 11))])
        s = (shifts[:, None] + s[None, :]).ravel()
    return float(np.min(-ta.exp_sum_laplace(weights, rates, s).imag))


# ---- the C file ---------------------------------------------------------------------------

def _braced(values: np.ndarray) -> list[str]:
    """`{a, b, ...},` filled up to the column limit as clang-format (.clang-format)
    lays it out: continuation lines aligned one column inside the brace."""
    items = [f"{float(v):.17g}," for v in values]
    items[-1] = items[-1][:-1] + "},"
    lines = ["    {" + items[0]]
    for item in items[1:]:
        if len(lines[-1]) + 1 + len(item) > C_COLUMNS:
            lines.append("     " + item)
        else:
            lines[-1] += " " + item
    return lines


def render(results: list[tuple[Problem, list[Fit], int]]) -> str:
    lines = [
        "/* Generated by tools/kernels.py; do not edit: change the tool and run "
        "python -m tools.kernels.",
        " * Sums of exponentials fitted to the exact laminar tube acoustics",
        " * (python/pam/acoustics/laminar_tube.py). Target: both errors below "
        f"{TARGET:.0%} over the band, where",
        " * the errors are the maximum relative error of the complex quantity and of its",
        " * dissipative (imaginary) part:",
        f" * ZIELKE:  Z = -dp/dx/(rho s U), Wo = R sqrt(omega/nu) in [{WO_BAND[0]:g}, "
        f"{WO_BAND[1]:g}];",
        f" * STOKES:  W~ of Vardy-Brown at s~ + 1/C*, the same Wo, Re in [{RE_BAND[0]:g}, "
        f"{RE_BAND[1]:g}];",
        f" * THERMAL: n of air (k = {K_AIR:g}), sqrt(Pr) Wo in [{WO_THERMAL[0]:g}, "
        f"{WO_THERMAL[1]:g}].",
        " * All weights and rates are positive (passive); the thermal weights sum to 1;",
        " * ZIELKE and STOKES share their rates (fitted together: the C core blends them).",
        " *",
        " * terms   error   dissipative-part error",
    ]
    for problem, fits, chosen in results:
        lines.append(f" * {problem.name}: {chosen} terms")
        for terms, f in enumerate(fits, start=1):
            mark = "  <- chosen" if terms == chosen else ""
            lines.append(f" *   {terms:2d}   {f.error:9.3e}   {f.loss_error:9.3e}{mark}")
    lines += [" */", '#include "pam_kernels.h"', ""]
    for problem, fits, chosen in results:
        f = fits[chosen - 1]
        lines += [f"const pam_kernel {problem.name} = {{", f"    {chosen},",
                  *_braced(f.weights), *_braced(f.rates), "};", ""]
    return "\n".join(lines[:-1]) + "\n"


def parse(text: str) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The (weights, rates) of each kernel object in a file render() wrote."""
    found = re.findall(r"const pam_kernel (\w+) = \{\s*(\d+),\s*\{([^}]*)\},\s*\{([^}]*)\},",
                       text)
    out = {}
    for name, terms, weights, rates in found:
        w = np.array([float(v) for v in weights.split(",")])
        n = np.array([float(v) for v in rates.split(",")])
        if not w.size == n.size == int(terms):
            raise ValueError(f"{name}: {terms} terms but {w.size} weights, {n.size} rates")
        out[name] = (w, n)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--output", type=Path, default=OUTPUT)
    args = ap.parse_args(argv)
    results = fit_all()
    for problem, fits, chosen in results:
        f = fits[chosen - 1]
        print(f"{problem.name}: {chosen} terms, error of {problem.quantity} {f.error:.2e}, "
              f"of its dissipative part {f.loss_error:.2e}, least dissipation "
              f"{passivity(problem, f.weights, f.rates):.3e}")
    args.output.write_text(render(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
