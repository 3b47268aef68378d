"""Regenerates docs/validation.md, section 10 (the core against Bergh and Tijdeman's
analytic response) and its figures: measures (tools.docs.bergh_tijdeman.measure, a few
minutes on one core) into docs/figures/bergh_tijdeman/results.json and a CSV per
response, then renders from those files (tools.docs.bergh_tijdeman.render).

    .venv/bin/python -m tools.docs.bergh_tijdeman [--render-only] [--checks-only]
"""

from __future__ import annotations

import argparse
import json

from tools.docs.bergh_tijdeman import measure, render
from tools.docs.bergh_tijdeman.settings import OUT, RESULTS


def main() -> None:
    parser = argparse.ArgumentParser(prog="python -m tools.docs.bergh_tijdeman",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--render-only", action="store_true",
                        help="re-render the figures and the section from results.json")
    parser.add_argument("--checks-only", action="store_true",
                        help="redo the time-domain checks only, keep the rest")
    args = parser.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    if args.checks_only:
        measure.save(measure.checks(json.loads(RESULTS.read_text())))
    elif not args.render_only:
        measure.save(measure.run())
    render.write()


if __name__ == "__main__":
    main()
