"""`pam compare`: configuration A (Model 1) against B (Model 2) in their periodic regimes."""

from __future__ import annotations

import argparse

from pam.cli import common
from pam.studies import (
    compare_traced,
    model_pair,
    plots,
    preflight_pairs,
    summary_columns,
    trace_columns,
    write_columns,
)

DESCRIPTION = ("Model 1 against Model 2 for the same parameters. " + common.REACHED
               + " Writes compare.csv (traces), compare_summary.csv, compare.png.")


def configure(p: argparse.ArgumentParser) -> None:
    common.add_io(p)
    common.add_rule(p)
    p.add_argument("--force", action="store_true", help="compare the force F2, not p2")
    common.add_sides(p)


def run(args: argparse.Namespace) -> None:
    values = common.values(args, fixed=("model",))
    quantity = "F2" if args.force else "p2"
    settings = common.settings(args, quantity)
    a, b = model_pair(values, common.sides(args))
    preflight_pairs([(a, b)])
    out = common.out_dir(args.out)
    with common.staged(out) as tmp:
        c, ra, rb = compare_traced(a, b, settings)
        write_columns(tmp / "compare.csv", trace_columns(ra, rb))
        write_columns(tmp / "compare_summary.csv", summary_columns(c), fmt="%.17g")
        plots.compare([ra.trace, rb.trace], common.labels(args), quantity, c,
                      tmp / "compare.png")
    unit, scale = ("N", 1.0) if args.force else ("kPa", 1e-3)
    first, second = common.labels(args)
    for label, result in ((f"A1 ({first})", c.a), (f"A2 ({second})", c.b)):
        if result.regime == "periodic":
            state = (f"{'periodic orbit' if result.periodic else 'not periodic'}, residual "
                     f"{result.residual:.1e}, largest |multiplier| {result.multiplier:.4f}, "
                     f"{result.periods} period integrations")
        else:
            state = (f"{f'periodic at {result.time:.3f} s' if result.periodic else 'not periodic'}"
                     f", {result.periods} periods")
        print(f"{label}: {result.amplitude * scale:.6g} {unit} peak to peak ({state})")
    flags = f"  [{', '.join(c.flags)}]" if c.flags else ""
    print(f"divergence (A1 - A2)/A2 = {c.divergence:+.3f} %{flags}")
    print(common.regime_line([(first, c.a), (second, c.b)]))
    common.done(out, ["compare.csv", "compare_summary.csv", "compare.png"])
