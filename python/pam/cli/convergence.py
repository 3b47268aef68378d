"""`pam convergence`: the amplitude of p2 in the periodic regime of one case against the
number of segments N of the lines (docs/model.md, section 13)."""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Sequence

from pam.cli import common
from pam.engine import map_ordered, params
from pam.model import PAPER_CASES
from pam.regime import Job, timed_job
from pam.studies import plots, validation, write_columns

DEFAULT_N_LIST = "1,2,4,8,16,32,64"
DESCRIPTION = (
    "The amplitude of p2 in the periodic regime of one case for every N of --n-list "
    "(N_L = N_0 = N; with model=2 N_L = N), its change from the previous N, and the "
    "observed order of convergence from the last three N. " + common.PERIODIC
    + " Writes convergence.csv and convergence.png.")
_SEGMENTS = ("N_L", "N_0")


def n_list(text: str) -> list[int]:
    """'1,2,4' -> [1, 2, 4]: distinct whole numbers the core accepts as N_L, increasing."""
    values = []
    for part in (p.strip() for p in text.split(",")):
        try:
            n = int(part)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{part!r} in {text!r} is not a whole "
                                             "number") from None
        try:
            params.check("N_L", n)
        except params.ParameterError as error:
            raise argparse.ArgumentTypeError(str(error)) from None
        values.append(n)
    if len(set(values)) != len(values) or values != sorted(values):
        raise argparse.ArgumentTypeError(f"{text!r}: give distinct values, increasing")
    return values


def configure(p: argparse.ArgumentParser) -> None:
    common.add_io(p)
    p.add_argument("--case", choices=tuple(PAPER_CASES),
                   help="start from a paper case (docs/model.md, section 11); --set applies on top")
    p.add_argument("--n-list", type=n_list, default=n_list(DEFAULT_N_LIST), metavar="N,N,..",
                   help=f"segment counts, comma-separated (default {DEFAULT_N_LIST})")
    common.add_rule(p)
    common.add_executor(p, workers=1)


def table(segments: Sequence[int], amplitudes: Sequence[float], periodic: Sequence[bool],
          settled: Sequence[float], wall: Sequence[float]) -> str:
    lines = ["    N   amplitude, kPa   change from previous N   periodic at   wall, s"]
    for i, n in enumerate(segments):
        change = "" if i == 0 else f"{100 * (amplitudes[i] / amplitudes[i - 1] - 1):+.3f} %"
        state = f"{settled[i]:.3f} s" if periodic[i] else "not periodic"
        lines.append(f"{n:5d}   {amplitudes[i] * 1e-3:14.4f}   {change:>22}   {state:>12}"
                     f"   {wall[i]:7.2f}")
    return "\n".join(lines)


def order_text(segments: Sequence[int], amplitudes: Sequence[float]) -> str:
    if len(segments) < 3:
        return "observed order: needs three N"
    n1, n2, n3 = segments[-3:]
    if n2 * n2 != n1 * n3:
        return f"observed order: the last three N ({n1}, {n2}, {n3}) are not in a constant ratio"
    p, monotone = validation.observed_order(amplitudes[-3:], n2 / n1)
    note = "" if monotone else " (the differences change sign: not in the asymptotic range)"
    return f"observed order from N = {n1}, {n2}, {n3}: {p:.2f}{note}"


def run(args: argparse.Namespace) -> None:
    values = {**(PAPER_CASES[args.case] if args.case else {}), **params.parse_sets(args.set)}
    for name in _SEGMENTS:
        if name in values:
            raise common.UsageError(f"--set {name}: N is what is varied; give --n-list")
    settings = common.settings(args)
    where = common.executor(args)
    lumped = int(params.full(values)["model"]) == 2
    configs = [validation.segmented(values, n) for n in args.n_list]
    for config in configs:
        params.preflight(config)
    jobs = [Job(config, settings) for config in configs]
    if not lumped:  # the paper's Model 2 as the reference line
        jobs.append(Job({**values, "model": 2}, settings))
    out = common.out_dir(args.out)
    began = time.perf_counter()
    with common.staged(out) as tmp:
        done = map_ordered(timed_job, jobs, where, desc="convergence")
        results, wall = [r for r, _ in done], [w for _, w in done]
        count = len(args.n_list)
        amp = [r.amplitude for r in results[:count]]
        columns = {"N": args.n_list, "amplitude_Pa": amp,
                   "change_percent": [math.nan] + [100 * (b / a - 1) for a, b in
                                                   zip(amp[:-1], amp[1:], strict=True)],
                   "periodic": [r.periodic for r in results[:count]],
                   "settled_s": [r.time for r in results[:count]], "wall_s": wall[:count],
                   "regime": [r.regime for r in results[:count]],
                   "residual": [r.residual for r in results[:count]],
                   "multiplier": [r.multiplier for r in results[:count]]}
        write_columns(tmp / "convergence.csv", columns, fmt="%.17g")
        label = "Model 2, N_L = N" if lumped else "Model 1, N_L = N_0 = N"
        refs = {} if lumped else {"Model 2 (the paper's, N_L = 1)": results[-1].amplitude}
        plots.convergence({label: (args.n_list, amp)}, refs, tmp / "convergence.png",
                          title=f"{args.case or 'custom'}: amplitude of p2 in the periodic "
                          "regime against N")
    print(f"amplitude of p2 against N for {args.case or 'the given parameters'} ({label}):")
    print(table(args.n_list, amp, columns["periodic"], columns["settled_s"], columns["wall_s"]))
    print(order_text(args.n_list, amp))
    print(common.regime_line([(f"N = {n}", r) for n, r in
                              zip(args.n_list, results[:count], strict=True)]))
    if not lumped:
        print(f"Model 2 (the paper's lumped bladder, N_L = 1): {results[-1].amplitude * 1e-3:.4f}"
              " kPa")
    print(f"wall time {time.perf_counter() - began:.2f} s")
    common.done(out, ["convergence.csv", "convergence.png"])
