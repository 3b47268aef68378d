"""Regenerates docs/calibration.md: measures (tools.docs.calibration.measure: the worked
example in a minute; the model-form study's traces, fits and scans, hours on two cores,
resumable) into docs/figures/calibration/, then renders the page from those files
(tools.docs.calibration.render).

    nice .venv/bin/python -m tools.docs.calibration [--workers 2] [--render-only]
        [--again example|truth|fits|scans ...]
"""

from __future__ import annotations

import argparse

from tools.docs.calibration import measure, render

PIECES = ("example", "truth", "fits", "scans")


def main() -> None:
    parser = argparse.ArgumentParser(prog="python -m tools.docs.calibration",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--render-only", action="store_true")
    parser.add_argument("--again", nargs="*", choices=PIECES, default=[],
                        help="measure these again even where their files are there")
    args = parser.parse_args()
    if not args.render_only:
        measure.run(args.workers, set(args.again))
    render.write()


if __name__ == "__main__":
    main()
