"""`pam loop`: the paper's closed loop (pam.fmu, muscle.fmu, controller.fmu, described
once as an SSP) run to its positioning point: the load, the duty, p2 and the force."""

from __future__ import annotations

import argparse

from fmpy.util import write_csv

from pam.cli import common
from pam.loop import (
    RUNNERS,
    SETTLE_FRACTION,
    WINDOW,
    LoopError,
    Task,
    check,
    columns_of,
    muscle,
    parse_sets,
    positioning,
    run_trace,
    ssd_xml,
)
from pam.loop import plots as loop_plots
from pam.studies import write_columns

DESCRIPTION = (
    "Run the closed loop of the paper's Fig. 1 (pam.fmu fills the muscle, muscle.fmu "
    "lifts the load, controller.fmu sets the duty from the load's lift at every PWM "
    "period start), described once as an SSP, with fixed communication steps. A PWM "
    "period must be a whole number of steps. Reports, from the lift x: the positioning "
    f"point x_inf, the mean of x over the whole PWM periods of the last {WINDOW:g} s "
    "(the positioning window); the steady error x_target - x_inf; the vibration, the "
    "peak to peak of x over that window; the settling time, the end of the first "
    f"period from which on every period's mean of x is within {100 * SETTLE_FRACTION:g} "
    "% of the step |x_inf - x(0)| of x_inf, if it stays there for the window's length. "
    "Writes loop.csv (fmpy's CSV: time, x, "
    "duty, p2, F, kappa, v), loop.png, loop_summary.csv and loop.ssd (the system "
    "structure that ran).")


def configure(p: argparse.ArgumentParser) -> None:
    common.add_loop_io(p)
    p.add_argument("--target", type=common.non_negative, metavar="METRES",
                   help="the target lift x_target (the same as --set x_target=...)")
    p.add_argument("--runner", choices=tuple(RUNNERS), default="container",
                   help="container: one FMU made by fmpy (default); libcosim; fmpy-ssp; "
                   "core: the three FMUs' units stepped in this process by the same "
                   "scheme (fmpy-ssp's numbers on the container's clock, to the bit)")


def run(args: argparse.Namespace) -> None:
    try:
        overrides = parse_sets(args.set)
        if args.target is not None:
            overrides["x_target"] = args.target
        task = Task(overrides, args.stop_time, args.step, args.runner)
        loop = check(task)
    except LoopError as error:
        raise common.UsageError(str(error)) from None
    out = common.out_dir(args.out)
    names = ["loop.csv", "loop.png", "loop_summary.csv", "loop.ssd"]
    x_target = loop.values["x_target"]
    with common.staged(out) as tmp:
        trace = run_trace(task)
        write_csv(tmp / "loop.csv", trace)
        result = positioning(trace, loop.n, x_target)
        write_columns(tmp / "loop_summary.csv", result.row(), fmt="%.17g")
        (tmp / "loop.ssd").write_bytes(ssd_xml(loop, task.stop_time))
        law = muscle.full_params(loop.unit_values()["muscle"])
        weight = law["M"] * law["g"]
        changed = ", ".join(f"{k}={v:g}" for k, v in overrides.items())
        loop_plots.run(columns_of(trace), result, x_target, weight, tmp / "loop.png",
                       f"closed loop, n = {loop.n:g} Hz, {args.runner}, step "
                       f"{args.step:g} s" + (f"; {changed}" if changed else ""))
    settled = (f"{result.settling_time:.3f} s" if result.settling_time == result.settling_time
               else "not settled")
    print(f"target {x_target * 1e3:.2f} mm: positioning point {result.x_inf * 1e3:.3f} mm, "
          f"steady error {result.steady_error * 1e3:.3f} mm, settling time {settled}")
    print(f"vibration at the positioning point: {result.vibration * 1e6:.2f} um peak to "
          f"peak ({'periodic' if result.periodic else 'not periodic'} over the window); "
          f"duty {result.duty_mean:.3f}, p2 {result.p2_mean * 1e-3:.1f} kPa "
          f"(+- {result.p2_ptp * 5e-4:.1f}), force {result.force_mean:.2f} N, M g "
          f"{weight:.2f} N")
    low = result.x_inf / law["L_n"] - result.kappa_ptp / 2
    volumes = [muscle.bladder_volume(law, k) for k in (low, low + result.kappa_ptp)]
    print(f"contraction swing there {100 * result.kappa_ptp:.4f} % of L_n; the ideal "
          f"braid's volume would swing {100 * abs(volumes[1] / volumes[0] - 1):.3f} % "
          "(pam.fmu holds it constant)")
    common.done(out, names)
