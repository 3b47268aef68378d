"""`pam simulate`: pam.fmu (or, with --fmi 3, pam3.fmu) through fmpy from t = 0; its
outputs as CSV and a plot."""

from __future__ import annotations

import argparse

from fmpy.util import write_csv

from pam.cli import common
from pam.engine import fmu, fmu3_path, fmu_path, params
from pam.studies import plots

DESCRIPTION = ("Run pam.fmu through fmpy from t = 0 and plot pS, p2, F2. Writes "
               "simulate.csv and simulate.png. --fmi 3 runs pam3.fmu, the same core as "
               "an FMI 3.0 FMU, instead.")


def configure(p: argparse.ArgumentParser) -> None:
    common.add_io(p)
    p.add_argument("--stop-time", type=common.positive, default=0.5, metavar="SECONDS")
    p.add_argument("--step", type=common.positive, default=1e-3, metavar="SECONDS",
                   help="communication step (default 1e-3)")
    p.add_argument("--fmi", type=int, choices=fmu.FMI_VERSIONS, default=2,
                   help="the FMU's FMI version: 2 pam.fmu (default), 3 pam3.fmu")


def run(args: argparse.Namespace) -> None:
    values = common.values(args)
    if args.step > args.stop_time:
        raise common.UsageError(f"--step {args.step:g} is longer than --stop-time "
                                f"{args.stop_time:g}")
    params.preflight(values)
    out = common.out_dir(args.out)
    path = fmu_path() if args.fmi == 2 else fmu3_path()
    with common.staged(out) as tmp:
        result = fmu.simulate(values, stop_time=args.stop_time, step=args.step,
                              tolerance=args.rtol, fmu=path, fmi=args.fmi)
        write_csv(tmp / "simulate.csv", result)
        columns = {name: result[name] for name in result.dtype.names}
        title = path.name + ("  " + ", ".join(f"{k}={v:g}" for k, v in values.items())
                             if values else "")
        plots.simulate(columns, tmp / "simulate.png", title)
    print(f"p2 at {result['time'][-1]:g} s: {result['p2'][-1] * 1e-3:.3f} kPa, "
          f"F2 {result['F2'][-1]:.3f} N")
    common.done(out, ["simulate.csv", "simulate.png"])
