"""`pam rig`: a synthetic rig's measured trace, made by the FMUs with chosen parameter
values and sampled as a rig samples it: for trying `pam fit` where the truth is known,
or for planning what an experiment can tell."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from pam import calibration as cal
from pam.cli import common
from pam.engine import params
from pam.loop import LoopError, parse_sets
from pam.studies import write_columns

DESCRIPTION = (
    "Simulate a rig: pam.fmu through fmpy with the --set values, its inputs as --command "
    "says (each a list of FROM:VALUE steps), or with --loop the closed loop's three FMUs "
    "as one container FMU (its duty the controller's); sample p2 (and with --loop the "
    "load's position x) every 1/--rate s for --duration s, add Gaussian noise of --noise "
    "and an offset of --offset per channel, from --seed. Writes rig.csv, the trace `pam "
    "fit` reads.")


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="the truth: a parameter of pam.fmu (with --loop: a loop parameter "
                   "or UNIT.NAME), repeatable")
    p.add_argument("--loop", action="store_true", help="the closed loop's rig")
    p.add_argument("--command", action="append", default=[], metavar="INPUT=T:V,...",
                   help="an input's steps, e.g. duty=0:0.5,1:0.7 (open loop only)")
    p.add_argument("--duration", type=common.positive, default=2.0, help="s (default 2)")
    p.add_argument("--rate", type=common.positive, default=1e3,
                   help="samples per second (default 1000)")
    p.add_argument("--noise", action="append", default=[], metavar="CH=SIGMA",
                   help="a channel's noise, its unit (default p2=1000, x=1e-4)")
    p.add_argument("--offset", action="append", default=[], metavar="CH=VALUE",
                   help="a channel's sensor offset (default p2=2000, x=5e-4)")
    p.add_argument("--seed", type=common.count, default=0, help="the noise's seed (0)")
    p.add_argument("--out", type=Path, default=Path("pam-out"), metavar="DIR",
                   help="folder for rig.csv (default: pam-out)")


def _pairs(items: list[str], option: str, known: tuple[str, ...]) -> dict[str, float]:
    out = {}
    for item in items:
        name, sep, raw = (part.strip() for part in item.partition("="))
        value = common.number(raw) if sep and raw else math.nan
        if name not in known or not math.isfinite(value):
            raise common.UsageError(f"{option} {item!r}: expected CH=VALUE with CH one of "
                                    f"{', '.join(known)}")
        out[name] = value
    return out


def _commands(items: list[str]) -> dict[str, tuple[tuple[float, float], ...]]:
    out = {}
    for item in items:
        name, _, rest = (part.strip() for part in item.partition("="))
        if name not in cal.INPUTS or not rest:
            raise common.UsageError(f"--command {item!r}: expected INPUT=T:V,... with INPUT "
                                    f"one of {', '.join(cal.INPUTS)}")
        steps = []
        for step in rest.split(","):
            at, colon, value = step.partition(":")
            try:
                pair = (float(at), float(value))
            except ValueError:
                raise common.UsageError(f"--command {item}: {step!r} is not T:V") from None
            if not colon or not all(math.isfinite(v) for v in pair):
                raise common.UsageError(f"--command {item}: {step!r} is not T:V")
            params.check(name, pair[1], f"--command {item}")
            steps.append(pair)
        if [t for t, _ in steps] != sorted({t for t, _ in steps}) or steps[0][0] != 0.0:
            raise common.UsageError(f"--command {item}: the times must start at 0 and increase")
        out[name] = tuple(steps)
    return out


def run(args: argparse.Namespace) -> None:
    if not cal.MIN_RATE <= args.rate <= cal.MAX_RATE:
        raise common.UsageError(f"--rate {args.rate:g}: pam fit takes {cal.MIN_RATE:g} to "
                                f"{cal.MAX_RATE:g} Hz")
    channels = ("p2", "x") if args.loop else ("p2",)
    noise = {**cal.NOISE, **_pairs(args.noise, "--noise", channels)}
    offset = {**cal.OFFSET, **_pairs(args.offset, "--offset", channels)}
    if any(v < 0 for v in noise.values()):
        raise common.UsageError("--noise: a noise must be >= 0")
    commands = _commands(args.command)
    if args.loop and commands:
        raise common.UsageError("--command: the loop's duty is the controller's and its "
                                "supply --set p_supply")
    try:
        truth = parse_sets(args.set) if args.loop else params.parse_sets(args.set)
    except LoopError as error:
        raise common.UsageError(str(error)) from None
    rig = cal.Rig(truth, args.duration, args.rate, commands, noise, offset, args.loop)
    out = common.out_dir(args.out)
    with common.staged(out) as tmp:
        write_columns(tmp / "rig.csv", cal.measured(rig, args.seed), fmt="%.12g")
    print(f"rig: {'the closed loop' if args.loop else 'pam.fmu'} with "
          f"{', '.join(f'{k}={v:g}' for k, v in truth.items()) or 'its defaults'}, "
          f"{args.duration:g} s at {args.rate:g} Hz, noise "
          f"{', '.join(f'{k} {noise[k]:g}' for k in channels)}, offset "
          f"{', '.join(f'{k} {offset[k]:g}' for k in channels)}, seed {args.seed}")
    common.done(out, ["rig.csv"])
