"""What every `pam` subcommand shares: option types and option groups, checking the
input before anything runs, and writing the outputs all or nothing. (The parser
class and UsageError are the package's, pam.cli, which imports none of the library.)

Command modules import this one and the library, never each other.
"""

from __future__ import annotations

import argparse
import math
import os
import shutil
import tempfile
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

from pam import regime
from pam.cli import UsageError
from pam.criteria import MAX_DIVERGENCE, Periodic, RepeatRule
from pam.engine import ENGINES, Executor, default_workers, params
from pam.loop import BINDINGS, STEP, STOP_TIME
from pam.regime import REGIMES, Settings
from pam.studies import Sides

RULE = RepeatRule()
PERIODIC = (f"The periodic regime: {regime.describe(Settings(rule=RULE))}. A run not "
            f"periodic after {RULE.cap:g} s simulated is flagged 'not periodic'. With "
            f"--regime periodic instead: "
            f"{regime.describe(Settings(rule=RULE, regime='periodic'))}.")
REACHED = (PERIODIC + " A2 below 1e-5*p_supply is flagged 'A2 near zero'. Divergence = "
           "(A1 - A2)/A2 in %, signed.")


# ---- option types: a bad value is a one-line error naming it ----------------------------

def number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def _finite_where(text: str, accepted: Callable[[float], bool], what: str) -> float:
    value = number(text)
    if not (math.isfinite(value) and accepted(value)):
        raise argparse.ArgumentTypeError(f"{text!r} is not {what}")
    return value


def positive(text: str) -> float:
    return _finite_where(text, lambda v: v > 0, "a positive number")


def non_negative(text: str) -> float:
    return _finite_where(text, lambda v: v >= 0, "a number >= 0")


def count(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None


def finite(text: str) -> float:
    return _finite_where(text, lambda v: True, "a finite number")


# ---- option groups ------------------------------------------------------------------------

def add_io(p: argparse.ArgumentParser) -> None:
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a parameter or input by its FMU name (repeatable), e.g. --set L0=1")
    p.add_argument("--out", type=Path, default=Path("pam-out"), metavar="DIR",
                   help="folder for the CSV and PNG files (default: pam-out)")
    p.add_argument("--rtol", type=positive, default=1e-6,
                   help="solver relative tolerance (default 1e-6, the FMU's default)")


def add_rule(p: argparse.ArgumentParser) -> None:
    """How the periodic regime is reached and recognised (pam.regime)."""
    p.add_argument("--engine", choices=ENGINES, default="cffi",
                   help="cffi: the C core in-process (default); fmu: pam.fmu via fmpy; "
                   "fmu3: pam3.fmu, its FMI 3.0 sibling, via fmpy")
    p.add_argument("--regime", choices=tuple(REGIMES), default="simulate",
                   help="how the periodic regime is reached (default simulate: the "
                   "transient period by period until a whole period repeats; periodic: "
                   "the orbit solved for by Newton shooting, with its residual and "
                   "Floquet multipliers; --cap, --change and --periods do not apply to "
                   "it)")
    p.add_argument("--cap", type=positive, default=RULE.cap, metavar="SECONDS",
                   help=f"simulated-time cap per run (default {RULE.cap:g})")
    p.add_argument("--change", type=positive, default=100 * RULE.rel_change,
                   metavar="PERCENT", help="largest change of a sample from one period to "
                   f"the next, in %% of the peak to peak (default {100 * RULE.rel_change:g})")
    p.add_argument("--periods", type=count, default=RULE.periods,
                   help=f"consecutive repeating periods required (default {RULE.periods})")
    p.add_argument("--min-time", type=non_negative, default=0.0, metavar="SECONDS",
                   help="no period ending before this counts (default 0)")


def add_executor(p: argparse.ArgumentParser, workers: int | None = None) -> None:
    workers = default_workers() if workers is None else workers
    p.add_argument("--workers", type=count, default=workers,
                   help=f"local worker processes (default {workers}"
                   + (": all cores" if workers > 1 else "") + "; 1 runs inline)")
    p.add_argument("--dask", metavar="tcp://HOST:PORT",
                   help="run on this Dask distributed scheduler instead")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def add_max_divergence(p: argparse.ArgumentParser) -> None:
    p.add_argument("--max-divergence", type=positive, default=MAX_DIVERGENCE,
                   metavar="PERCENT", help="|divergence| above this is undesirable "
                   f"(default {MAX_DIVERGENCE:g})")


def add_sides(p: argparse.ArgumentParser) -> None:
    """--a/--b: the two configurations compared, the paper's Model 1 and Model 2 unless
    told otherwise."""
    for side, default in (("a", "model=1"), ("b", "model=2")):
        p.add_argument(f"--{side}", default=default, metavar="NAME=VALUE,...",
                       help=f"configuration {side.upper()}: overrides of the common --set "
                       f"values (default {default}), e.g. --b model=1,N_L=32,N_0=32")


def add_comparison(p: argparse.ArgumentParser) -> None:
    """What every comparison of two configurations over a grid takes: the parameters and
    outputs, the regime's rule, the threshold, the workers and the two sides."""
    add_io(p)
    add_rule(p)
    add_max_divergence(p)
    add_executor(p)
    add_sides(p)


def add_uncertainty(p: argparse.ArgumentParser, samples: int) -> None:
    """--uncertainty FIT.json: the scan of parameter sets drawn from a `pam fit`."""
    p.add_argument("--uncertainty", type=Path, metavar="FIT.json",
                   help="also scan --samples parameter sets drawn from this fit (pam fit's "
                   "fit.json): the estimated parameters from the multivariate normal of its "
                   "estimates and covariance, truncated to its bounds (any it could not "
                   "identify uniform over its bounds); every value gets the probability of "
                   "being undesirable and the 5-95 %% range of each amplitude")
    p.add_argument("--samples", type=count, default=samples,
                   help=f"parameter sets drawn with --uncertainty (default {samples})")
    p.add_argument("--seed", type=count, default=0,
                   help="seed of the draws (default 0: the same sets every run)")


def add_loop_io(p: argparse.ArgumentParser) -> None:
    """The closed loop's --set (loop parameters and UNIT.NAME), --out, --step and
    --stop-time (pam loop, pam loop-scan)."""
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a loop parameter (" + ", ".join(BINDINGS) + ") or "
                   "any unit's variable as UNIT.NAME (pam.L=1, muscle.c=200), repeatable")
    p.add_argument("--out", type=Path, default=Path("pam-out"), metavar="DIR",
                   help="folder for the CSV and PNG files (default: pam-out)")
    p.add_argument("--step", type=positive, default=STEP, metavar="SECONDS",
                   help=f"communication step (default {STEP:g}); a PWM "
                   "period must be a whole number of steps")
    p.add_argument("--stop-time", type=positive, default=STOP_TIME,
                   metavar="SECONDS",
                   help=f"simulated time (default {STOP_TIME:g})")


# ---- checking: everything is validated before anything runs or is written -------------

def values(args: argparse.Namespace, fixed: Sequence[str] = ()) -> dict[str, float]:
    found = params.parse_sets(args.set)
    for name in fixed:
        if name in found:
            raise UsageError(f"--set {name}: {name} is fixed by this command "
                             "(A against B: use --a/--b)")
    return found


def check_rtol(args: argparse.Namespace) -> None:
    if args.rtol >= 1:
        raise UsageError(f"--rtol {args.rtol:g}: must be below 1")


def settings(args: argparse.Namespace, quantity: str = "p2") -> Settings:
    if args.periods < 1:
        raise UsageError(f"--periods {args.periods}: must be at least 1")
    check_rtol(args)
    rule = RepeatRule(args.change / 100, args.periods, args.cap, args.min_time)
    if args.regime == "periodic" and args.engine != "cffi":
        # shooting sets the solver's state at every period start (pam_run_set_state);
        # through the FMU that would be fmi2SetFMUstate, which the fmu engine lacks
        raise UsageError(f"--regime periodic needs --engine cffi, not {args.engine}")
    return Settings(args.engine, rule, quantity, args.rtol, args.regime)


def regime_line(results: Sequence[tuple[str, Periodic]]) -> str:
    """One line on how the runs reached their periodic regime; for shooting, the worst
    residual and the largest multiplier, and which run had them."""
    if not results or all(r.regime == "simulate" for _, r in results):
        return "regime simulate"
    name, worst = max(results, key=lambda item: item[1].residual)
    top, big = max(results, key=lambda item: item[1].multiplier)
    return (f"regime periodic (Newton shooting): residual ||Phi_T(x) - x|| at most "
            f"{worst.residual:.1e} (1e5 Pa, 1 m/s; {name}), largest |Floquet multiplier| "
            f"{big.multiplier:.4f} ({top})")


def executor(args: argparse.Namespace) -> Executor:
    if args.workers < 1:
        raise UsageError(f"--workers {args.workers}: must be at least 1")
    if args.dask is not None and not args.dask.strip():
        raise UsageError("--dask: give the scheduler address, e.g. tcp://127.0.0.1:8786")
    return Executor(args.workers, args.dask, not args.no_progress)


def sides(args: argparse.Namespace) -> Sides:
    return params.parse_list(args.a, "--a"), params.parse_list(args.b, "--b")


def labels(args: argparse.Namespace) -> tuple[str, str]:
    paper = (args.a, args.b) == ("model=1", "model=2")
    return ("Model 1", "Model 2") if paper else (f"A: {args.a}", f"B: {args.b}")


def out_dir(out: Path) -> Path:
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out}: exists and is not a folder")
    return out


# ---- output ---------------------------------------------------------------------------

@contextmanager
def staged(out: Path) -> Iterator[Path]:
    """A scratch folder beside `out` (same file system): its files are moved into
    `out` only when the block succeeds, so a failure leaves nothing behind."""
    anchor = out.resolve()
    while not anchor.exists():
        anchor = anchor.parent
    scratch = Path(tempfile.mkdtemp(prefix=".pam-partial-", dir=anchor))
    try:
        yield scratch
        out.mkdir(parents=True, exist_ok=True)
        for item in sorted(scratch.iterdir()):
            os.replace(item, out / item.name)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def done(out: Path, names: Sequence[str]) -> None:
    print(f"wrote {', '.join(names)} to {out}")
