"""Regenerates the measured numbers and figures of docs/validation.md, sections 1-9:
measures (tools.docs.validation.measure, a few minutes on two cores) into
docs/figures/validation/results.json, figures and CSVs beside it, then renders the page
from those files (tools.docs.validation.render), keeping the sections other families
write.

    .venv/bin/python -m tools.docs.validation [--workers 2] [--render-only] [--resume]
"""

from __future__ import annotations

import argparse
import os

from tools.docs.validation import measure, render
from tools.docs.validation.settings import OUT


def main() -> None:
    parser = argparse.ArgumentParser(prog="python -m tools.docs.validation",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--render-only", action="store_true",
                        help="re-render the figures and the Markdown from results.json")
    parser.add_argument("--resume", action="store_true",
                        help="keep the steps already in results.json, run the others")
    args = parser.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    if not args.render_only:
        measure.run(args.workers, args.resume)
    render.write()


if __name__ == "__main__":
    main()
