"""Regenerates docs/periodic.md: measures (tools.docs.periodic.measure, a few minutes on
two cores: the scans of docs/reproduction.md by shooting, and runs simulated to 10 s)
into docs/figures/, then renders the page from docs/figures/periodic/results.json
(tools.docs.periodic.render).

    nice .venv/bin/python -m tools.docs.periodic [--workers 2] [--render-only]
        [--paired-only]
"""

from __future__ import annotations

import argparse

from tools.docs.periodic import measure, render


def main() -> None:
    parser = argparse.ArgumentParser(prog="python -m tools.docs.periodic",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--render-only", action="store_true")
    parser.add_argument("--paired-only", action="store_true",
                        help="only compare the scans already written with the simulated ones")
    args = parser.parse_args()
    if args.paired_only:
        measure.paired_only()
    elif not args.render_only:
        measure.run(args.workers)
    render.write()


if __name__ == "__main__":
    main()
