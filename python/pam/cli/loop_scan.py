"""`pam loop-scan`: the closed loop's vibration at the positioning point against the PWM
frequency, beside the frequencies the paper's algorithm (Model 1 against Model 2,
`pam scan`) calls undesirable for the same pam.fmu geometry."""

from __future__ import annotations

import argparse
import time

import numpy as np

from pam import calibration as cal
from pam import regime
from pam.cli import common
from pam.loop import (
    LINES,
    MODELS,
    REGIMES,
    RUNNERS,
    TRANSIENT,
    WINDOW,
    LoopError,
    Task,
    check,
    frequencies,
    loop_scan,
    parse_sets,
    scan_configs,
)
from pam.loop import plots as loop_plots
from pam.regime import Settings
from pam.studies import write_columns

DESCRIPTION = (
    "Run the closed loop (as `pam loop` does) at every PWM frequency of a geometric "
    "range, each snapped to the nearest frequency whose period is a whole number of "
    "steps, with the paper's one cell per line (N_L = N_0 = 1) and with converged lines "
    "(N_L = N_0 = 32), each with pam.fmu's Model 1 (waves in the bladder) and Model 2 "
    "(a lumped bladder); the vibration is the peak to peak of the lift over the whole "
    f"periods of the last {WINDOW:g} s, and (V1 - V2)/V2 what the bladder's waves do to "
    "it. Beside it, the paper's algorithm for the same "
    "pam.fmu parameters on each line model: Model 1 against Model 2 (on the same "
    "pipeline), square valve, at the duty the Model 1 loop holds at that frequency; "
    "undesirable where |divergence| > --max-divergence (or it is NaN). Those runs reach "
    f"their periodic regime as `pam scan`'s do: {regime.describe(Settings())}. With "
    "--regime periodic, each loop's positioning point is instead its periodic orbit, "
    "solved for by shooting on the loop's PWM period map (the three units stepped in "
    f"process as the runners step the FMUs), from {TRANSIENT:g} s simulated from rest or "
    "from the neighbouring frequency's orbit; the numbers are taken over whole periods "
    "of the orbit spanning the positioning window, the settling time is not measured "
    "(NaN), and the paper's algorithm runs by shooting too: "
    f"{regime.describe(Settings(regime='periodic'))}. The CSV records the regime, the "
    "residual of the period map and the largest Floquet multiplier of every run. Writes "
    "loop_scan.csv and loop_scan.png. With --uncertainty FIT.json (from `pam fit`), also "
    "over --samples parameter sets drawn from the fit: per line model, P(undesirable) and "
    "the 5-95 % points of the vibrations and amplitudes, as columns of loop_scan.csv; "
    "loop_scan.png then shades each frequency by its probability.")


def configure(p: argparse.ArgumentParser) -> None:
    common.add_loop_io(p)
    p.add_argument("--from", dest="start", type=common.positive, default=5.0,
                   metavar="HZ", help="lowest frequency (default 5)")
    p.add_argument("--to", dest="stop", type=common.positive, default=200.0,
                   metavar="HZ", help="highest frequency (default 200)")
    p.add_argument("--points", type=common.count, default=24,
                   help="frequencies, geometrically spaced (default 24)")
    p.add_argument("--regime", choices=REGIMES, default="simulate",
                   help="simulate: run the experiment (default); periodic: solve for the "
                   "loop's periodic orbit by shooting")
    p.add_argument("--runner", choices=tuple(RUNNERS), default="container",
                   help="how a simulated run is made (default container; core: the units "
                   "in process, the same numbers to the bit as fmpy-ssp on the "
                   "container's clock); --regime periodic always steps them in process")
    common.add_max_divergence(p)
    common.add_executor(p)
    common.add_uncertainty(p, samples=16)


def run(args: argparse.Namespace) -> None:
    where = common.executor(args)
    try:
        overrides = parse_sets(args.set)
        for name in ("n", "N_L", "N_0", "pam.model"):
            if name in overrides:
                raise LoopError(f"--set {name}: it is what the scan varies")
        values = frequencies(args.start, args.stop, args.points, args.step)
        # each configuration once, at the lowest frequency (the longest period)
        for _, _, config in scan_configs():
            check(Task({**overrides, **config, "n": values[0]}, args.stop_time, args.step,
                       args.runner))
        record, draws = _draws(args, overrides)
        if record is not None:
            overrides = {**cal.loop_fixed(record), **overrides, **draws[0]}
    except LoopError as error:
        raise common.UsageError(str(error)) from None
    out = common.out_dir(args.out)
    began = time.perf_counter()

    def scan_one(values_of: dict[str, float]) -> object:
        return loop_scan(values_of, values, args.stop_time, args.step, where,
                         max_divergence=args.max_divergence, regime=args.regime,
                         runner=args.runner)

    with common.staged(out) as tmp:
        result = scan_one(overrides)
        columns = result.columns()
        title = f"closed loop, {len(values)} frequencies, step {args.step:g} s"
        if record is not None:
            spread = cal.loop_spread(overrides, draws[1:], scan_one)
            columns |= spread
            cal.loop_scan_figure(result, spread, tmp / "loop_scan.png", title, args.samples)
        else:
            loop_plots.scan(result, tmp / "loop_scan.png", title)
        write_columns(tmp / "loop_scan.csv", columns, fmt="%.17g")
    print(f"loop scan of n from {values[0]:.4g} to {values[-1]:.4g} Hz, {len(values)} "
          f"frequencies x {len(LINES) * len(MODELS)} configurations, regime "
          f"{args.regime}: "
          f"{time.perf_counter() - began:.1f} s "
          f"wall on {where.describe()}")
    for line in LINES:
        flagged = np.array(result.undesirable(line))
        ratio = result.vibration_divergence(line)
        vibration = result.vibration(line) * 1e6

        def median(mask: np.ndarray, ratio: np.ndarray = ratio) -> str:
            return f"{np.median(ratio[mask]):+.0f} %" if mask.any() else "-"

        bands = ", ".join(f"{lo:.4g}" if lo == hi else f"{lo:.4g}-{hi:.4g}"
                          for lo, hi in result.bands(line)) or "none"
        unsettled = sum(not p.periodic for model in MODELS
                        for p in result.points[line, model])
        print(f"{line}: undesirable bands {bands}; load vibration Model 1 against Model 2 "
              f"(median): {median(flagged)} where undesirable, {median(~flagged)} "
              f"elsewhere; Model 1 vibration {vibration.min():.3g} to {vibration.max():.3g}"
              f" um p-p; {unsettled} runs not periodic at the end")
    if args.regime == "periodic":
        runs = [p for points in result.points.values() for p in points]
        print(f"loop orbits: residual at most {np.nanmax([p.residual for p in runs]):.1e}, "
              f"largest |Floquet multiplier| {np.nanmax([p.multiplier for p in runs]):.4f}; "
              + common.regime_line([(f"n = {n:.4g} Hz", c.a) for line in LINES
                                    for n, c in zip(result.values, result.comparisons[line],
                                                    strict=True)]
                                   + [(f"n = {n:.4g} Hz", c.b) for line in LINES
                                      for n, c in zip(result.values, result.comparisons[line],
                                                      strict=True)]))
    common.done(out, ["loop_scan.csv", "loop_scan.png"])



def _draws(args: argparse.Namespace, overrides: dict[str, float]
           ) -> tuple[cal.FitRecord | None, list[dict[str, float]]]:
    """The fit of --uncertainty: its estimates, then --samples sets drawn from it, by
    the loop's names; LoopError naming what cannot be used."""
    if args.uncertainty is None:
        return None, []
    if args.samples < 2:
        raise LoopError(f"--samples {args.samples}: must be at least 2")
    try:
        record = cal.load(args.uncertainty)
        names = cal.loop_names(record)
    except cal.RecordError as error:
        raise LoopError(str(error)) from None
    for name in names.values():
        if name in overrides:
            raise LoopError(f"--set {name}: {args.uncertainty} estimated it")
    sets = [dict(record.estimates)] + cal.draw(record, args.samples, args.seed)
    return record, [{names[k]: v for k, v in s.items()} for s in sets]
