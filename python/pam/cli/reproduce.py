"""`pam reproduce`: the paper's figures 4-7 and the table of their divergences."""

from __future__ import annotations

import argparse

from pam.cli import common
from pam.studies import case_pairs, preflight_pairs, reproduce

DESCRIPTION = ("Figures 4-7 of the paper (both models, sine valve pressure, 0.5 s) as PNG "
               "and CSV, and reproduce.md / reproduce.csv: A1, A2, our divergence and the "
               "paper's. --set applies to every case (for sensitivity studies). "
               + common.REACHED)


def configure(p: argparse.ArgumentParser) -> None:
    common.add_io(p)
    common.add_rule(p)


def run(args: argparse.Namespace) -> None:
    values = common.values(args, fixed=("model",))
    settings = common.settings(args)
    preflight_pairs(case_pairs(values))
    out = common.out_dir(args.out)
    with common.staged(out) as tmp:
        table = reproduce(tmp, values, settings)
        names = sorted(item.name for item in tmp.iterdir())
    print(table, end="")
    common.done(out, names)
