"""`pam profile`: the pressure at every node of the segmented lines (docs/model.md, section 13)
over position and time, in which the waves can be seen travelling and reflecting."""

from __future__ import annotations

import argparse

from pam.cli import common
from pam.engine import params
from pam.studies import profile, write_columns

DEFAULT_SEGMENTS = 32  # one cell has two nodes per line and shows no waves
DESCRIPTION = (
    "Pressure at every node of the pipeline and the bladder over time (core API), drawn "
    "over position and time: the waves travel and reflect. Unless --set gives N_L (and, "
    f"for model 1, N_0), each line has {DEFAULT_SEGMENTS} segments. Writes profile.csv "
    "(time, pS, p2, then every node pressure in Pa), profile_nodes.csv (where each node "
    "sits: line 1 pipeline / 2 bladder, index, x in m) and profile.png.")


def configure(p: argparse.ArgumentParser) -> None:
    common.add_io(p)
    p.add_argument("--stop-time", type=common.positive, default=0.05, metavar="SECONDS",
                   help="simulated time (default 0.05)")
    p.add_argument("--start-time", type=common.non_negative, default=0.0, metavar="SECONDS",
                   help="first profile drawn (default 0; the run starts at 0 regardless)")
    p.add_argument("--step", type=common.positive, default=1e-4, metavar="SECONDS",
                   help="time between profiles, each a solver stop (default 1e-4)")


def run(args: argparse.Namespace) -> None:
    values = params.parse_sets(args.set)
    if args.start_time >= args.stop_time:
        raise common.UsageError(f"--start-time {args.start_time:g} is not before "
                                f"--stop-time {args.stop_time:g}")
    if args.step > args.stop_time - args.start_time:
        raise common.UsageError(f"--step {args.step:g} is longer than the span drawn, "
                                f"{args.stop_time - args.start_time:g} s")
    common.check_rtol(args)
    lumped = int(params.full(values)["model"]) == 2
    values.setdefault("N_L", DEFAULT_SEGMENTS)
    if not lumped:
        values.setdefault("N_0", DEFAULT_SEGMENTS)
    params.preflight(values)
    out = common.out_dir(args.out)
    with common.staged(out) as tmp:
        prof = profile.space_time(values, args.stop_time, args.step, args.rtol,
                                  args.start_time)
        write_columns(tmp / "profile.csv", profile.columns(prof), fmt="%.17g")
        write_columns(tmp / "profile_nodes.csv", profile.node_columns(prof), fmt="%.17g")
        segments = f"N_L = {values['N_L']:g}" + ("" if lumped else f", N_0 = {values['N_0']:g}")
        profile.plot(prof, tmp / "profile.png",
                     title=f"model {params.full(values)['model']:g}, {segments}")
    print(f"{prof.time.size} profiles of {prof.pressure.shape[1]} nodes from {prof.time[0]:g} "
          f"to {prof.time[-1]:g} s; p2 at the end {prof.p2[-1] * 1e-3:.3f} kPa")
    common.done(out, ["profile.csv", "profile_nodes.csv", "profile.png"])
