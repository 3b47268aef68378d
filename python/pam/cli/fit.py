"""`pam fit`: the free parameters estimated from a measured trace by nonlinear least
squares through the C core, with their standard errors, correlations and
identifiability; fit.json, fit.png and a table."""

from __future__ import annotations

import argparse
import hashlib
import math
import time
from pathlib import Path

from pam import calibration as cal
from pam.cli import common
from pam.engine import params
from pam.loop import LoopError, parse_sets

DESCRIPTION = (
    "Estimate the --free parameters (any parameter of pam.fmu by its name; in a loop fit "
    "a loop parameter or UNIT.NAME) from DATA.csv by bounded nonlinear least squares "
    "(scipy.optimize.least_squares), every run through the C core and the FMU's own "
    "solver. DATA.csv: a header line, a 'time' column in s (100 Hz to 20 kHz, uneven "
    "allowed) and any of the inputs as the rig commanded them, 'p_supply' (Pa) and "
    "'duty' (1), each held to the next sample (a missing one stays at its --set or start "
    "value), and the measured 'p2' (Pa) and, for the closed loop, 'x' (m; its column makes "
    "the fit a loop fit, as --loop does, and then the controller sets the duty). Besides "
    "the model's parameters, --free takes per channel CH a sensor offset CH.offset and "
    "gain CH.gain, and a time shift 'shift' (s) between command and measurement: the fit "
    "compares gain*model(t - shift) + offset with the sample at t. Bounds LO:HI default "
    "to a factor 100 either way of the start value within what the model accepts. Each "
    "channel's residuals are divided by its noise (its residual RMS after a first pass, "
    "unless --weight gives it). The Jacobian comes from central differences of core runs "
    "in parallel; a parameter whose column is (numerically) a combination of the others "
    "is named not identifiable and gets no error bar. Writes fit.json and fit.png.")


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("data", type=Path, metavar="DATA.csv", help="the measured trace")
    p.add_argument("--free", action="append", default=[], metavar="NAME[=LO:HI]",
                   help="a parameter to estimate, repeatable (e.g. zeta=5:100, p2.offset, "
                   "shift=-0.01:0.01)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a fixed parameter, or a free one's start value; repeatable")
    p.add_argument("--loop", action="store_true",
                   help="fit the closed loop (implied by a column 'x')")
    p.add_argument("--weight", action="append", default=[], metavar="CH=W",
                   help="divide channel CH's residuals by 1/W instead of by its noise")
    p.add_argument("--window", metavar="T0:T1",
                   help="fit only the samples from T0 to T1 (the file's times, s)")
    p.add_argument("--rtol", type=common.positive, default=cal.RTOL,
                   help=f"the runs' relative tolerance (default {cal.RTOL:g})")
    p.add_argument("--diff-step", type=common.positive, default=cal.DIFF_STEP,
                   help="relative step of the Jacobian's central differences (default "
                   f"{cal.DIFF_STEP:g})")
    p.add_argument("--workers", type=common.count, default=common.default_workers(),
                   help="threads for the Jacobian's core runs (default: all cores)")
    p.add_argument("--out", type=Path, default=Path("pam-out"), metavar="DIR",
                   help="folder for fit.json and fit.png (default: pam-out)")


def _window(text: str | None) -> tuple[float, float] | None:
    if text is None:
        return None
    low, colon, high = text.partition(":")
    try:
        start, stop = float(low), float(high)
    except ValueError:
        raise common.UsageError(f"--window {text!r}: expected T0:T1 in s") from None
    if not colon or not (math.isfinite(start) and math.isfinite(stop) and start < stop):
        raise common.UsageError(f"--window {text}: need finite T0 < T1")
    return start, stop


def _weights(items: list[str], channels: tuple[str, ...]) -> dict[str, float] | None:
    if not items:
        return None
    out: dict[str, float] = {}
    for item in items:
        name, sep, raw = (part.strip() for part in item.partition("="))
        if not sep or name not in channels:
            raise common.UsageError(f"--weight {item!r}: expected CH=W with CH one of the "
                                    f"data's channels ({', '.join(channels)})")
        value = common.number(raw) if raw else math.nan
        if not (math.isfinite(value) and value > 0):
            raise common.UsageError(f"--weight {item}: W must be a positive number")
        out[name] = value
    return out


def _plant(args: argparse.Namespace, trace: cal.Trace, loop: bool
           ) -> tuple[cal.OpenLoop | cal.ClosedLoop, dict[str, float], float]:
    """The model to fit, its fixed values and its PWM frequency."""
    inputs = cal.changes(trace.time, trace.inputs)
    if loop:
        try:
            base = parse_sets(args.set)
        except LoopError as error:
            raise common.UsageError(str(error)) from None
        plant: cal.OpenLoop | cal.ClosedLoop = cal.ClosedLoop(base, inputs, rtol=args.rtol)
        frequency = plant.start("n")
    else:
        base = params.parse_sets(args.set)
        plant = cal.OpenLoop(base, inputs, rtol=args.rtol)
        frequency = params.full(base)["n"]
    for name in trace.inputs:
        if name in base:
            raise common.UsageError(f"--set {name}: the data's column {name!r} gives it")
    return plant, base, frequency


def run(args: argparse.Namespace) -> None:
    window = _window(args.window)
    if args.workers < 1:
        raise common.UsageError(f"--workers {args.workers}: must be at least 1")
    if args.rtol >= 1:
        raise common.UsageError(f"--rtol {args.rtol:g}: must be below 1")
    try:
        trace = cal.read_trace(args.data, loop=True if args.loop else None)
        loop = "x" in trace.channels or args.loop
        plant, base, frequency = _plant(args, trace, loop)
        cal.check_length(trace, 1.0 / frequency, window)
        free = cal.resolve(args.free, (plant.start, plant.limits), tuple(trace.channels))
    except (cal.TraceError, cal.FreeError, LoopError) as error:
        raise common.UsageError(str(error)) from None
    weights = _weights(args.weight, tuple(trace.channels))
    out = common.out_dir(args.out)
    began = time.perf_counter()
    result = cal.fit(plant, trace, free, cal.Settings(window, weights, args.diff_step,
                                                      args.workers))
    wall = time.perf_counter() - began
    entry = cal.record(result, loop=loop, base=base, data=str(args.data), window=window,
                       rtol=args.rtol)
    entry["data_sha256"] = hashlib.sha256(args.data.read_bytes()).hexdigest()
    with common.staged(out) as tmp:
        cal.write_json(tmp / "fit.json", entry)
        cal.fit_figure(result, tmp / "fit.png", trace.start)
    kind = "the closed loop" if loop else "pam.fmu open loop"
    print(f"fit of {len(free)} parameter(s) of {kind} to {result.samples.size} samples of "
          f"{', '.join(result.measured)}: {wall:.1f} s wall, {args.workers} worker(s)")
    print(cal.table(result))
    common.done(out, ["fit.json", "fit.png"])
