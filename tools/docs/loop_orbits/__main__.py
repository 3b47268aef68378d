"""Regenerates the closed loop's scan by shooting and its section of docs/closed-loop.md:
measures (tools.docs.loop_orbits.measure, a few minutes on two cores) into
docs/figures/closed_loop_periodic/, then renders section 10 from those files and the
simulated scan of section 5 (tools.docs.loop_orbits.render).

    nice .venv/bin/python -m tools.docs.loop_orbits [--workers 2] [--render-only]
"""

from __future__ import annotations

import argparse

from pam.engine import Executor
from tools.docs.loop_orbits import measure, render
from tools.docs.loop_orbits.settings import OUT


def main() -> None:
    parser = argparse.ArgumentParser(prog="python -m tools.docs.loop_orbits",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--render-only", action="store_true")
    args = parser.parse_args()
    if not args.render_only:
        OUT.mkdir(parents=True, exist_ok=True)
        measure.measure(Executor(args.workers, progress=False))
    render.write()


if __name__ == "__main__":
    main()
