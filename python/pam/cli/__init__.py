"""`pam`: simulate the FMU, compare Model 1 with Model 2, scan for undesirable PWM
frequencies, map the divergence over two parameters, reproduce the paper's figures,
look at the segmented lines (profile, convergence), check their small-signal
response against Bergh and Tijdeman's (bergh-tijdeman), and run the closed loop of
valve, muscle, load and controller (loop, loop-scan).

Exit status: 0 done, 2 bad input (one line on stderr, nothing written), 1 a failure
while running (one line on stderr, nothing written). All input is checked before any
run starts; outputs are written to a hidden folder beside --out and moved in at the end.

Each subcommand is a module of this package exposing NAME, HELP, DESCRIPTION,
configure(parser) and run(args); the parser is built from the list COMMANDS.

May import every other subpackage.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from pam import __version__
from pam.cli import (
    bergh_tijdeman,
    common,
    compare,
    convergence,
    loop,
    loop_scan,
    profile,
    reproduce,
    scan,
    simulate,
)
from pam.cli import map as map_command
from pam.engine import params

__all__ = ["COMMANDS", "build_parser", "main"]

COMMANDS = (simulate, compare, scan, map_command, reproduce, profile, convergence,
            bergh_tijdeman, loop, loop_scan)


def build_parser() -> argparse.ArgumentParser:
    top = common.Parser(prog="pam", description=__doc__.split("\n\n")[0],
                        formatter_class=argparse.RawDescriptionHelpFormatter)
    top.add_argument("--version", action="version", version=f"pam {__version__}")
    sub = top.add_subparsers(dest="command", required=True, metavar="COMMAND",
                             parser_class=common.Parser)
    for command in COMMANDS:
        p = sub.add_parser(command.NAME, help=command.HELP, description=command.DESCRIPTION)
        command.configure(p)
        p.set_defaults(run=command.run)
    return top


def _one_line(error: BaseException) -> str:
    return " ".join(str(error).split()) or type(error).__name__


def main(argv: Sequence[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
        args.run(args)
    except (common.UsageError, params.ParameterError) as error:
        print(f"pam: error: {_one_line(error)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("pam: interrupted; nothing written", file=sys.stderr)
        return 130
    except BrokenPipeError:  # stdout closed early (pam ... | head): the files are written
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except Exception as error:  # a run failed: report it in one line, not a traceback
        print(f"pam: failed: {_one_line(error)}", file=sys.stderr)
        return 1
    return 0
