"""Regenerates docs/figures/ablation/ and sections 11 and 12 of docs/validation.md (the
orifice laws; what each new piece of physics changes, by fidelity level): measures
(tools.docs.ablation.measure), then renders from the files it wrote
(tools.docs.ablation.render).

    .venv/bin/python -m tools.docs.ablation [--workers 2] [--waveform sine square]
        [--points 200] [--regime periodic] [--resume] [--render-only]

Every result is written as soon as it is measured, so --resume continues an interrupted
run. Not run in CI: the full-option scans take from tens of minutes (sine) to hours
(square) on two cores.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from tools.docs.ablation import measure, render
from tools.docs.ablation.settings import LEVELS, OUT, WAVEFORMS


def main() -> None:
    parser = argparse.ArgumentParser(prog="python -m tools.docs.ablation",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--waveform", nargs="+", choices=tuple(WAVEFORMS),
                        default=list(WAVEFORMS))
    parser.add_argument("--points", type=int, default=200)
    parser.add_argument("--levels", nargs="+", choices=LEVELS, default=list(LEVELS),
                        help="the fidelity levels whose scans are run")
    parser.add_argument("--regime", choices=("simulate", "periodic"), default="periodic",
                        help="how the scans reach the periodic regime (pam scan --regime); "
                             "the committed results are by shooting")
    parser.add_argument("--out", type=Path, default=OUT)
    parser.add_argument("--resume", action="store_true",
                        help="keep the CSVs already written, run the others")
    parser.add_argument("--render-only", action="store_true",
                        help="only redraw the figures and the section from the CSVs")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    if not args.render_only:
        measure.run(args.out, args.workers, args.waveform, args.points, args.levels,
                    args.regime, args.resume)
    render.write(args.out)


if __name__ == "__main__":
    main()
