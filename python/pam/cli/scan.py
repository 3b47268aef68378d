"""`pam scan`: the paper's steps 1-4 at every value of one parameter (n by default)."""

from __future__ import annotations

import argparse
import time

from pam import calibration as cal
from pam.cli import common
from pam.engine import params
from pam.studies import plots, preflight_pairs, scan, scan_pairs, write_columns

DESCRIPTION = ("Compare Model 1 with Model 2 at every point of a range of n (or of "
               "--param). " + common.REACHED + " Lists the undesirable values (|divergence| "
               "> --max-divergence, or NaN), groups consecutive ones into bands and, with "
               "--target, names the nearest acceptable values (within the threshold and not "
               "flagged). With --uncertainty FIT.json (from `pam fit`), the scan at the fit's "
               "estimates and over --samples parameter sets drawn from it: every value gets "
               "P(undesirable) and the 5-95 % points of A1, A2 and the divergence, as "
               "columns of scan.csv, and scan.png shades each value by its probability. "
               "Writes scan.csv and scan.png.")


def configure(p: argparse.ArgumentParser) -> None:
    common.add_comparison(p)
    p.add_argument("--param", default="n", metavar="NAME", help="scanned parameter (n)")
    p.add_argument("--from", dest="start", type=common.finite, help="first value (n: 5)")
    p.add_argument("--to", dest="stop", type=common.finite, help="last value (n: 200)")
    p.add_argument("--points", type=common.count, default=200, help="number of values (200)")
    p.add_argument("--log", action="store_true", help="geometric spacing")
    p.add_argument("--target", type=common.finite, metavar="VALUE",
                   help="name the nearest acceptable values below and above this one")
    common.add_uncertainty(p, samples=64)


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
    record, names = _record(args, values)
    if record is not None:
        fitted = {names[n]: v for n, v in record.estimates.items()}
        values = {**_fixed(record, names, args.param), **values, **fitted}
        draws = [{names[n]: v for n, v in d.items()} for d in
                 cal.draw(record, args.samples, args.seed)]
    preflight_pairs(scan_pairs(values, args.param, points, sides))
    out = common.out_dir(args.out)
    unit = str(params.table()[args.param]["unit"])
    began = time.perf_counter()
    with common.staged(out) as tmp:
        result = scan(values, args.param, points, settings, where, args.max_divergence, sides)
        columns = result.columns()
        if record is not None:
            spread = cal.scan_spread(values, args.param, points, draws, settings, where,
                                     args.max_divergence, sides).columns()
            columns |= spread
            cal.scan_figure(args.param, unit, result.values, columns, spread,
                            args.max_divergence, tmp / "scan.png", args.samples, args.log)
        else:
            plots.scan(args.param, result.values, result.points, args.max_divergence,
                       tmp / "scan.png", log=args.log, unit=unit)
        wall = time.perf_counter() - began
        write_columns(tmp / "scan.csv", columns, fmt="%.17g")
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
    if record is not None:
        _print_spread(record, args, result.values, columns["p_undesirable"])
    if args.target is not None:
        below, above = result.nearest(args.target)
        print(f"nearest acceptable to {fmt(args.target)}: below {_show(below, unit)}, "
              f"above {_show(above, unit)}")
    common.done(out, ["scan.csv", "scan.png"])


def _record(args: argparse.Namespace, values: dict[str, float]
            ) -> tuple[cal.FitRecord | None, dict[str, str]]:
    """The fit of --uncertainty and pam.fmu's name of each parameter it estimated."""
    if args.uncertainty is None:
        return None, {}
    if args.samples < 2:
        raise common.UsageError(f"--samples {args.samples}: must be at least 2")
    try:
        record = cal.load(args.uncertainty)
        names = cal.pam_names(record)
    except cal.RecordError as error:
        raise common.UsageError(str(error)) from None
    for name in names.values():
        if name in values:
            raise common.UsageError(f"--set {name}: {args.uncertainty} estimated it")
        if name == args.param:
            raise common.UsageError(f"--param {name}: {args.uncertainty} estimated it")
    return record, names


def _fixed(record: cal.FitRecord, names: dict[str, str], scanned: str) -> dict[str, float]:
    """The fit's fixed values that are pam.fmu's, but for what the scan sets itself (the
    model of each side and the scanned parameter)."""
    table = params.table()
    fixed = {k: v for k, v in record.fixed.items() if k in table} if not record.loop else {
        k.partition(".")[2] if k.startswith("pam.") else k: v for k, v in record.fixed.items()
        if (k.startswith("pam.") and k[4:] in table) or k in table}
    return {k: v for k, v in fixed.items() if k not in ("model", scanned)
            and k not in names.values()}


def _print_spread(record: cal.FitRecord, args: argparse.Namespace, values: object,
                  probability: object) -> None:
    import numpy as np

    p = np.asarray(probability)
    v = np.asarray(values)
    sure, unsure = v[p >= 0.95], v[(p > 0.05) & (p < 0.95)]
    print(f"uncertainty: {args.samples} parameter sets drawn from {record.source} "
          f"(seed {args.seed}): {record.describe()}")
    print(f"undesirable with probability >= 0.95: {sure.size} of {v.size}; uncertain "
          f"(0.05 < P < 0.95): {unsure.size}" + (": " + ", ".join(fmt(x) for x in unsure)
                                                  if unsure.size else ""))
