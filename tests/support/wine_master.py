"""The C master of tests/c/fmi_script.c on both platforms: the linux64 build on an FMU's
.so, and the win64 build on its .dll under wine, given the same call script; it speaks
FMI 2.0 or 3.0 as the binary does. Also turns rows of the bad-input matrix of either
version into script lines, and reads the transcripts back."""

import ctypes as C
import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

from support.fmus import BUILD, Fmu
from support.matrix_probe import reach
from support.matrix_rows import Row

LINUX_MASTER = BUILD / "fmi_script"
WIN64_MASTER = BUILD / "win64" / "fmi_script.exe"
WINE_PREFIX = BUILD / "wineprefix"
# a guard against a hang, not a measurement: the longest script takes seconds
TIMEOUT = 600


@dataclass
class Run:
    returncode: int
    lines: list[str]
    stderr: str

    def tail(self) -> str:
        return "\n".join(self.lines[-20:]) + "\n-- stderr:\n" + self.stderr[-2000:]


def run_master(command: list[str], script: str, env: dict[str, str] | None = None) -> Run:
    """Runs a master with the script on stdin. Every stream is a file, never a pipe: the
    first wine program of a server starts wine's services, which inherit its streams and
    live on after it, so reading a pipe to its end would wait for them."""
    with tempfile.TemporaryFile("w+") as stdin, tempfile.TemporaryFile("w+") as out, \
            tempfile.TemporaryFile("w+") as err:
        stdin.write(script)
        stdin.seek(0)
        done = subprocess.run(command, stdin=stdin, stdout=out, stderr=err, env=env,
                              timeout=TIMEOUT)
        out.seek(0)
        err.seek(0)
        # text mode: the win64 master's "\r\n" reads as "\n"
        return Run(done.returncode, out.read().splitlines(), err.read())


def linux_run(so: Path, guid: str, script: str) -> Run:
    return run_master([str(LINUX_MASTER), str(so), guid], script)


class Wine:
    """wine in a prefix of the build tree, with nothing on the console from wine itself
    and no offer to install Mono or Gecko (a win64 FMU needs neither)."""

    def __init__(self, prefix: Path = WINE_PREFIX) -> None:
        self.program = shutil.which("wine")
        self.env = {**os.environ, "WINEPREFIX": str(prefix), "WINEDEBUG": "-all",
                    "WINEDLLOVERRIDES": "mscoree,mshtml="}
        self.env.pop("DISPLAY", None)  # no window, not even an error dialogue

    def missing(self) -> str | None:
        if self.program is None:
            return "wine is not installed (scripts/setup.sh installs wine and wine64)"
        if not WIN64_MASTER.is_file():
            return f"{WIN64_MASTER} is missing: build with scripts/setup.sh"
        return None

    def prepare(self) -> Run:
        """Creates or updates the prefix (about 10 s the first time): the master without
        arguments prints its usage and stops."""
        return run_master([self.program, str(WIN64_MASTER)], "", self.env)

    def run(self, dll: Path, guid: str, script: str) -> Run:
        return run_master([self.program, str(WIN64_MASTER), windows_path(dll), guid], script,
                          self.env)


def windows_path(path: Path) -> str:
    """A prefix maps drive Z: to the Unix root."""
    return "Z:" + str(path.resolve()).replace("/", "\\")


# -- transcripts


def rows(lines: list[str]) -> list[list[float]]:
    """The "row T V..." lines of a transcript, as numbers."""
    return [[float(x) for x in line.split()[1:]] for line in lines if line.startswith("row ")]


def log_entry(line: str) -> tuple[int, str, str]:
    """(status, category, message) of a "log" line."""
    _, status, category, message = line.split(" ", 3)
    return int(status), category, message


def statuses(lines: list[str]) -> list[tuple[str, str]]:
    """(call, status) of each "status" line."""
    return [tuple(line.split()[1:3]) for line in lines if line.startswith("status ")]


def sections(lines: list[str]) -> dict[str, list[str]]:
    """The lines after each "mark TEXT" line up to the next, by TEXT."""
    out: dict[str, list[str]] = {}
    current = None
    for line in lines:
        if line.startswith("mark "):
            current = line[5:]
            out[current] = []
        elif current is not None:
            out[current].append(line)
    return out


# -- matrix rows as script lines


class Untranslatable(Exception):
    """A call the script language has no words for (NULL pointers, FMU states...)."""


class AnyStatus(int):
    """What a Recorder answers: the status is only known once the script runs, so the
    matrix's own assertions about it (in reach) hold here, and the transcript is checked
    instead."""

    def __eq__(self, other: object) -> bool:
        return True

    def __ne__(self, other: object) -> bool:
        return False

    __hash__ = int.__hash__


# the script's words for the calls of either FMI version (tests/c/fmi_script.c)
SETTERS = {"SetReal": "real", "SetInteger": "integer", "SetBoolean": "boolean",
           "SetFloat64": "real", "SetInt32": "integer", "SetInt64": "int64",
           "SetUInt64": "uint64"}
GETTERS = {"GetReal": "get", "GetInteger": "get_integer", "GetBoolean": "get_boolean",
           "GetFloat64": "get", "GetInt32": "get_integer", "GetInt64": "get_int64",
           "GetUInt64": "get_uint64"}
PLAIN = {"EnterInitializationMode": "enter", "ExitInitializationMode": "exit",
         "Terminate": "terminate", "Reset": "reset", "EnterConfigurationMode": "configure",
         "ExitConfigurationMode": "unconfigure"}
REALS = ("SetReal", "SetFloat64")


def number(x: float) -> str:
    """The shortest text that reads back as x: the master reads nan and inf itself."""
    return repr(float(x))


def whole(x: object) -> str:
    return str(int(x))  # an FMI 3.0 Boolean arrives as True or False


def array(x: object, count: int) -> list:
    if not isinstance(x, C.Array) or len(x) < count:
        raise Untranslatable("not an array of the count")
    return list(x)[:count]


def values_of(args: tuple) -> tuple:
    """(refs, count, values) of a getter's or setter's call: FMI 3.0's nValues must be
    the count, the only one a script line can say."""
    if len(args) == 4 and args[3] != args[1]:
        raise Untranslatable("a count of values other than the count of references")
    return args[:3]


def script_line(fn: str, args: tuple) -> str:
    if fn in SETTERS:
        refs, count, values = values_of(args)
        show = number if fn in REALS else whole
        pairs = zip(array(refs, count), array(values, count), strict=True)
        return " ".join([SETTERS[fn], *(f"{r} {show(v)}" for r, v in pairs)])
    if fn in GETTERS:
        refs, count, values = values_of(args)
        array(values, count)
        return " ".join([GETTERS[fn], *map(str, array(refs, count))])
    if fn in PLAIN and not args:
        return PLAIN[fn]
    if fn == "DoStep" and args[2] == 1 and None not in args:
        return f"dostep {number(args[0])} {number(args[1])}"
    if fn in ("SetupExperiment", "EnterInitializationMode") and len(args) == 5:
        tol_defined, tol, start, stop_defined, stop = args
        word = "experiment" if fn == "SetupExperiment" else "enter"
        return (f"{word} {int(tol_defined)} {number(tol)} {number(start)} "
                f"{int(stop_defined)} {number(stop)}")
    raise Untranslatable(fn)


class Recorder:
    """Stands in for raw_fmi.Instance or raw_fmi3.Instance: each call of a row's act and
    prep becomes a script line; anything else a row would use (its FMU-state bytes, say)
    is untranslatable."""

    messages: tuple = ()

    def __init__(self) -> None:
        self.lines: list[str] = []

    def __call__(self, fn: str, *args: object) -> int:
        self.lines.append(script_line(fn, args))
        return AnyStatus(0)

    def __getattr__(self, name: str) -> object:
        raise Untranslatable(name)


@dataclass
class ScriptedRow:
    row: Row
    reach: list[str]  # into the row's state, prep included
    call: list[str]  # the row's call


def translate(row: Row, vr_of: dict[str, int], spec: Fmu) -> ScriptedRow | None:
    """The row of the FMU's matrix as script lines, or None if the script cannot say it."""
    if row.null_instance:
        return None
    if row.instantiate is not None:
        guid = row.instantiate.get("guid")
        if set(row.instantiate) != {"guid"} or not guid:
            return None
        return ScriptedRow(row, [], [f"instantiate matrix {guid}"])
    try:
        before = Recorder()
        reach(before, row, vr_of, spec)
        if row.prep and not row.extra.get("prep_before_init"):
            row.prep(before)
        call = Recorder()
        row.act(call)
    except Untranslatable:
        return None
    return ScriptedRow(row, ["instantiate matrix", *before.lines], call.lines)


def matrix_script(scripted: list[ScriptedRow]) -> str:
    """One script for all rows, each on a fresh instance; marks divide the transcript."""
    out = []
    for k, s in enumerate(scripted):
        out += [f"mark {k} reach", *s.reach, f"mark {k} call", *s.call, f"mark {k} after"]
        out += ["free"] if s.row.instantiate is not None else ["reset", "free"]
    return "\n".join(out) + "\n"
