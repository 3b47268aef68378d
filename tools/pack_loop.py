"""Packs the closed loop: build/loop.ssp (SystemStructure.ssd of pam.loop.system and the
three FMUs the package ships, or the $PAM_FMU, $PAM_MUSCLE_FMU, $PAM_CONTROLLER_FMU
overrides) and build/loop.fmu, the same system as one container FMU made by fmpy from
that SSD, which any FMI 2.0 co-simulation tool imports as one unit.

    .venv/bin/python -m tools.pack_loop [--out build] [--step 1e-4] [--set NAME=VALUE]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pam.loop import STEP, STOP_TIME, LoopError, Task, build_container, check, pack, parse_sets


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("build"), metavar="DIR")
    parser.add_argument("--step", type=float, default=STEP,
                        help=f"the container's communication step (default {STEP:g} s)")
    parser.add_argument("--stop-time", type=float, default=STOP_TIME,
                        help=f"the default experiment's stop time (default {STOP_TIME:g})")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    args = parser.parse_args(argv)
    try:
        task = Task(parse_sets(args.set), args.stop_time, args.step)
        loop = check(task)
    except LoopError as error:
        print(f"pack_loop: error: {error}", file=sys.stderr)
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    ssp = pack(loop, args.out / "loop.ssp", stop_time=args.stop_time)
    container = build_container(ssp, args.out / "loop.fmu", args.step)
    print(f"wrote {ssp} and {container} (step {args.step:g} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
