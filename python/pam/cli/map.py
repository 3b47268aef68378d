"""`pam map`: the divergence over a grid of two parameters, as a heat map."""

from __future__ import annotations

import argparse

from pam.cli import common
from pam.engine import params
from pam.studies import divergence_map, map_pairs, plots, preflight_pairs, write_columns

DESCRIPTION = ("The divergence over a grid of two parameters. " + common.REACHED
               + " Writes map.csv and map.png.")


def configure(p: argparse.ArgumentParser) -> None:
    common.add_comparison(p)
    for axis, example in (("x", "n:5:200:20"), ("y", "L0:0.5:3:6")):
        p.add_argument(f"--{axis}", required=True, metavar="NAME:FROM:TO:POINTS[:log]",
                       help=f"the {axis} axis, e.g. {example}")


def run(args: argparse.Namespace) -> None:
    values = common.values(args, fixed=("model",))
    settings = common.settings(args)
    where = common.executor(args)
    x_name, x = params.parse_axis(args.x, "--x")
    y_name, y = params.parse_axis(args.y, "--y")
    if x_name == y_name:
        raise common.UsageError(f"--x and --y both scan {x_name}")
    for name in (x_name, y_name):
        if name in values:
            raise common.UsageError(f"--set {name}: it is a mapped parameter")
    sides = common.sides(args)
    preflight_pairs(map_pairs(values, x_name, x, y_name, y, sides))
    out = common.out_dir(args.out)
    with common.staged(out) as tmp:
        result = divergence_map(values, x_name, x, y_name, y, settings, where,
                                args.max_divergence, sides)
        write_columns(tmp / "map.csv", result.columns(), fmt="%.17g")
        plots.heat_map(x_name, result.x, y_name, result.y, result.divergence(),
                       result.flagged(), args.max_divergence, tmp / "map.png")
    bad = sum(p.undesirable(args.max_divergence) for p in result.points)
    print(f"divergence over {x_name} x {y_name} ({len(x)} x {len(y)}): {bad} points "
          f"undesirable, {int(result.flagged().sum())} flagged")
    first, second = common.labels(args)
    xx, yy = result.columns()[x_name], result.columns()[y_name]
    print(common.regime_line(
        [(f"{label} at {x_name} = {xv:.4g}, {y_name} = {yv:.4g}", run)
         for xv, yv, p in zip(xx, yy, result.points, strict=True)
         for label, run in ((first, p.a), (second, p.b))]))
    common.done(out, ["map.csv", "map.png"])
