"""`pam scan`: the paper's steps 1-4 at every value of one parameter (n by default)."""

from __future__ import annotations

import argparse
import time

from pam.cli import common
from pam.engine import params
from pam.studies import plots, preflight_pairs, scan, scan_pairs, write_columns

DESCRIPTION = ("Compare Model 1 with Model 2 at every point of a range of n (or of "
               "--param). " + common.REACHED + " Lists the undesirable values (|divergence| "
               "> --max-divergence, or NaN), groups consecutive ones into bands and, with "
               "--target, names the nearest acceptable values (within the threshold and not "
               "flagged). Writes scan.csv and scan.png.")


def configure(p: argparse.ArgumentParser) -> None:
    common.add_io(p)
    common.add_rule(p)
    common.add_max_divergence(p)
    common.add_executor(p)
    common.add_sides(p)
    p.add_argument("--param", default="n", metavar="NAME", help="scanned parameter (n)")
    p.add_argument("--from", dest="start", type=common.finite, help="first value (n: 5)")
    p.add_argument("--to", dest="stop", type=common.finite, help="last value (n: 200)")
    p.add_argument("--points", type=common.count, default=200, help="number of values (200)")
    p.add_argument("--log", action="store_true", help="geometric spacing")
    p.add_argument("--target", type=common.finite, metavar="VALUE",
                   help="name the nearest acceptable values below and above this one")


def fmt(value: float) -> str:
    return f"{value:.4g}"


def _show(value: float | None, unit: str) -> str:
    return "none in the range" if value is None else f"{fmt(value)} {unit}"


def run(args: argparse.Namespace) -> None:
    values = common.values(args, fixed=("model",))
    settings = common.settings(args)
    where = common.executor(args)
    if args.param == "n":  # the paper's question: which PWM frequencies to avoid
        args.start = 5.0 if args.start is None else args.start
        args.stop = 200.0 if args.stop is None else args.stop
    if args.start is None or args.stop is None:
        raise common.UsageError(f"--param {args.param}: give --from and --to")
    points = params.scan_values(args.param, args.start, args.stop, args.points, args.log,
                                f"--from {args.start:g} --to {args.stop:g} --points "
                                f"{args.points}")
    if args.param in values:
        raise common.UsageError(f"--set {args.param}: it is the scanned parameter")
    sides = common.sides(args)
    preflight_pairs(scan_pairs(values, args.param, points, sides))
    out = common.out_dir(args.out)
    unit = str(params.table()[args.param]["unit"])
    began = time.perf_counter()
    with common.staged(out) as tmp:
        result = scan(values, args.param, points, settings, where, args.max_divergence, sides)
        wall = time.perf_counter() - began
        write_columns(tmp / "scan.csv", result.columns(), fmt="%.17g")
        plots.scan(args.param, result.values, result.points, args.max_divergence,
                   tmp / "scan.png", log=args.log, unit=unit)
    bad = [v for v, u in zip(result.values, result.undesirable, strict=True) if u]
    flagged = [(v, p.flags) for v, p in zip(result.values, result.points, strict=True)
               if p.flags]
    print(f"scan of {args.param} from {fmt(args.start)} to {fmt(args.stop)} {unit}, "
          f"{len(points)} points: {wall:.2f} s wall on {where.describe()}, engine "
          f"{args.engine}, regime {args.regime}")
    print(f"undesirable (|divergence| > {args.max_divergence:g} %): {len(bad)} of "
          f"{len(points)}: " + (", ".join(fmt(v) for v in bad) or "none"))
    print("undesirable bands: " + (", ".join(
        fmt(lo) if lo == hi else f"{fmt(lo)}-{fmt(hi)}" for lo, hi in result.bands())
        or "none"))
    print(f"flagged: {len(flagged)}" + "".join(
        f"\n  {fmt(v)}: {', '.join(f)}" for v, f in flagged))
    first, second = common.labels(args)
    print(common.regime_line(
        [(f"{label} at {args.param} = {fmt(v)}", run) for v, p in
         zip(result.values, result.points, strict=True)
         for label, run in ((first, p.a), (second, p.b))]))
    if args.target is not None:
        below, above = result.nearest(args.target)
        print(f"nearest acceptable to {fmt(args.target)}: below {_show(below, unit)}, "
              f"above {_show(above, unit)}")
    common.done(out, ["scan.csv", "scan.png"])
