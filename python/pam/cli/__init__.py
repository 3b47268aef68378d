"""`pam`: simulate the FMU, compare Model 1 with Model 2, scan for undesirable PWM
frequencies, map the divergence over two parameters, reproduce the paper's figures,
look at the segmented lines (profile, convergence), check their small-signal
response against Bergh and Tijdeman's (bergh-tijdeman), and run the closed loop of
valve, muscle, load and controller (loop, loop-scan); and estimate parameters with
their uncertainty from a rig's measured trace (fit).

Exit status: 0 done, 2 bad input (one line on stderr, nothing written), 1 a failure
while running (one line on stderr, nothing written). All input is checked before any
run starts; outputs are written to a hidden folder beside --out and moved in at the end.

Each subcommand is a module of this package exposing DESCRIPTION, configure(parser)
and run(args), on the shared options of cli.common; COMMANDS names each with its
one-line help. A command's module is imported only when that command is parsed (its
--help included), so that `pam --help` and `pam --version` load none of the library
(numpy, scipy, matplotlib, fmpy, dask, cffi).

May import every other subpackage.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence
from types import ModuleType
from typing import Any

from pam import __version__

__all__ = ["COMMANDS", "main"]


class UsageError(Exception):
    """Bad command-line input: exit status 2 with this one-line message."""


class Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(message)


class Command:
    """A subcommand: its name and one-line help, and the module that defines the rest
    (`__name__`, as a module's own), imported by `load()`."""

    def __init__(self, module: str, name: str, help: str) -> None:
        self.__name__ = f"{__name__}.{module}"
        self.NAME = name
        self.HELP = help

    def load(self) -> ModuleType:
        return importlib.import_module(self.__name__)


COMMANDS = (
    Command("simulate", "simulate", "run pam.fmu through fmpy; plot pS, p2, F2"),
    Command("compare", "compare", "Model 1 against Model 2: amplitudes, divergence"),
    Command("scan", "scan", "the paper's steps 1-4 over a frequency range"),
    Command("map", "map", "divergence over two parameters (heat map)"),
    Command("reproduce", "reproduce", "the paper's figures 4-7 and their table"),
    Command("profile", "profile", "space-time picture of pressure along pipeline and bladder"),
    Command("convergence", "convergence", "amplitude of p2 against the number of segments N"),
    Command("bergh_tijdeman", "bergh-tijdeman",
            "small-signal response of a tube and volume against Bergh and Tijdeman"),
    Command("loop", "loop",
            "the closed loop (valve, muscle, load, controller) to a target position"),
    Command("loop_scan", "loop-scan",
            "the load's vibration against the PWM frequency, beside the paper's algorithm"),
    Command("rig", "rig", "a synthetic rig's measured trace, made by the FMUs"),
    Command("fit", "fit", "estimate parameters from a measured trace, with their uncertainty"),
)


class CommandParser(Parser):
    """A subcommand's parser, configured by the command's module the first time it
    parses: argparse hands a subparser the rest of the command line through
    parse_known_args."""

    def __init__(self, *, command: Command | None = None, **options: Any) -> None:
        super().__init__(**options)
        self.command = command

    def parse_known_args(self, args: Sequence[str] | None = None,  # type: ignore[override]
                         namespace: argparse.Namespace | None = None
                         ) -> tuple[argparse.Namespace, list[str]]:
        if self.command is not None:
            module = self.command.load()
            self.command = None
            self.description = module.DESCRIPTION
            module.configure(self)
            self.set_defaults(run=module.run)
        return super().parse_known_args(args, namespace)


def build_parser() -> argparse.ArgumentParser:
    top = Parser(prog="pam", description=__doc__.split("\n\n")[0],
                 formatter_class=argparse.RawDescriptionHelpFormatter)
    top.add_argument("--version", action="version", version=f"pam {__version__}")
    sub = top.add_subparsers(dest="command", required=True, metavar="COMMAND",
                             parser_class=CommandParser)
    for command in COMMANDS:
        sub.add_parser(command.NAME, help=command.HELP, command=command)
    return top


def _one_line(error: BaseException) -> str:
    return " ".join(str(error).split()) or type(error).__name__


def main(argv: Sequence[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
        args.run(args)
    except UsageError as error:
        print(f"pam: error: {_one_line(error)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("pam: interrupted; nothing written", file=sys.stderr)
        return 130
    except BrokenPipeError:  # stdout closed early (pam ... | head): the files are written
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except Exception as error:
        # a bad parameter value, found by pam.engine.params (loaded by then, if it was),
        # is bad input; anything else is a failed run: one line, not a traceback
        params = sys.modules.get("pam.engine.params")
        if params is not None and isinstance(error, params.ParameterError):
            print(f"pam: error: {_one_line(error)}", file=sys.stderr)
            return 2
        print(f"pam: failed: {_one_line(error)}", file=sys.stderr)
        return 1
    return 0
