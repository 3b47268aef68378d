"""The cffi binding of the C core: the FMU's own physics and solver as a batch engine."""

import threading
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache

import cffi
import numpy as np

from pam.engine.native import c_api_header, core_library


@dataclass(frozen=True)
class Stats:
    """CVODE's counters, summed over the restarts of one run."""

    steps: int
    rhs_evals: int
    err_test_fails: int
    nonlin_conv_fails: int
    jac_evals: int
    restarts: int


class CoreError(RuntimeError):
    """The core rejected the parameters or the solver failed; the message says which."""


_LOADING = threading.Lock()
# s simulated per communication point at most in Run.advance_to: the core allows 2e6
# steps between two, and with the wall memories at rtol 1e-6 a run takes about 2e5 per
# simulated second
PIECE = 4.0


@cache
def _loaded() -> tuple[cffi.FFI, object]:
    ffi = cffi.FFI()
    # pam_api.h is written to be read as it is, once its preprocessor lines are dropped
    text = c_api_header().read_text()
    ffi.cdef("\n".join(line for line in text.splitlines() if not line.startswith("#")))
    return ffi, ffi.dlopen(str(core_library()))


def _library() -> tuple[cffi.FFI, object]:
    """The one FFI and library of the process; threads (e.g. Dask's) share it."""
    with _LOADING:
        return _loaded()


def library() -> tuple[cffi.FFI, object]:
    """The same, for the modules that call other parts of the library
    (pam.loop.in_process)."""
    return _library()


def variables() -> list[dict[str, object]]:
    """The settable-variable table of the C core (name, vr, kind, bounds...)."""
    ffi, lib = _library()
    rows = []
    v = ffi.new("pam_var_info *")
    for i in range(lib.pam_var_count()):
        lib.pam_var_get(i, v)
        rows.append({
            "name": ffi.string(v.name).decode(),
            "vr": v.vr,
            "kind": ("Real", "Integer", "Boolean")[v.kind],
            "causality": ("input", "parameter")[v.causality],
            "start": v.start,
            "min": v.min,
            "max": v.max,
            "min_open": bool(v.min_open),
            "unit": ffi.string(v.unit).decode(),
        })
    return rows


@cache
def _starts_cached() -> tuple[tuple[str, float], ...]:
    return tuple((str(row["name"]), float(row["start"])) for row in variables())


def _starts() -> dict[str, float]:
    """The defaults by name; read once (a Run is created per point of a scan)."""
    return dict(_starts_cached())


@cache
def _output_names() -> tuple[str, ...]:
    ffi, lib = _library()
    return tuple(ffi.string(lib.pam_out_name(i)).decode() for i in range(lib.pam_out_count()))


def _params(values: Mapping[str, float]) -> tuple[object, object]:
    """The C configuration block: (owner, pointer); the owner must outlive the pointer."""
    ffi, lib = _library()
    owner = ffi.new("char[]", lib.pam_config_size())
    par = ffi.cast("struct pam_config *", owner)
    lib.pam_config_defaults(par)
    msg = ffi.new("char[]", 256)
    for name, value in values.items():
        index = lib.pam_var_find(name.encode())
        if index < 0:
            raise CoreError(f"unknown parameter {name!r}")
        if lib.pam_config_set(par, index, float(value), msg, 256):
            raise CoreError(ffi.string(msg).decode())
    return owner, par


def _stats(raw: object) -> Stats:
    return Stats(raw.steps, raw.rhs_evals, raw.err_test_fails, raw.nonlin_conv_fails,
                 raw.jac_evals, raw.restarts)


def _columns(t: np.ndarray, out: np.ndarray) -> dict[str, np.ndarray]:
    return {"time": t} | {name: out[:, i] for i, name in enumerate(_output_names())}


def simulate(
    params: Mapping[str, float] | None,
    t_out: np.ndarray,
    *,
    rtol: float = 1e-6,
) -> tuple[dict[str, np.ndarray], Stats]:
    """Integrates from t_out[0], stopping the solver at every t_out[i] as the FMU does
    at its communication points. Returns every output and local at t_out, and stats."""
    ffi, lib = _library()
    t = np.ascontiguousarray(t_out, dtype=float)
    out = np.empty((t.size, lib.pam_out_count()))
    owner, par = _params(params or {})
    done = ffi.new("int *")
    stats = ffi.new("pam_stats *")
    msg = ffi.new("char[]", 512)
    status = lib.pam_simulate(
        par, rtol, ffi.from_buffer("double[]", t), t.size,
        ffi.from_buffer("double[]", out), done, stats, msg, 512)
    del owner
    if status:
        raise CoreError(ffi.string(msg).decode())
    return _columns(t, out), _stats(stats)


class Run:
    """A simulation that goes on where the last call stopped, e.g. period by period
    until the periodic regime is reached. Use it as a context manager, or close()."""

    def __init__(self, params: Mapping[str, float] | None = None, *, rtol: float = 1e-6,
                 t0: float = 0.0) -> None:
        ffi, lib = _library()
        owner, par = _params(params or {})
        msg = ffi.new("char[]", 512)
        handle = lib.pam_run_create(par, rtol, t0, msg, 512)
        self._nstates = int(lib.pam_state_count(par))
        self._flow: tuple | None = None
        del owner
        if handle == ffi.NULL:
            raise CoreError(ffi.string(msg).decode())
        self._handle = ffi.gc(handle, lib.pam_run_free)
        full = _starts() | dict(params or {})
        lumped = int(full["model"]) == 2
        self._sizes = (int(full["N_L"]) + 1, 1 if lumped else int(full["N_0"]) + 1)

    def advance(self, t_out: np.ndarray) -> dict[str, np.ndarray]:
        """Advances through t_out (increasing, not before `time`); outputs at each."""
        ffi, lib = _library()
        t = np.ascontiguousarray(t_out, dtype=float)
        out = np.empty((t.size, lib.pam_out_count()))
        done = ffi.new("int *")
        msg = ffi.new("char[]", 512)
        if lib.pam_run_advance(self._handle, ffi.from_buffer("double[]", t), t.size,
                               ffi.from_buffer("double[]", out), done, msg, 512):
            raise CoreError(ffi.string(msg).decode())
        return _columns(t, out)

    def advance_to(self, t_end: float) -> dict[str, np.ndarray]:
        """Advances to t_end through stops PIECE apart; the outputs at t_end."""
        out = self.advance(np.append(np.arange(PIECE, t_end - 0.5 * PIECE, PIECE), t_end))
        return {name: column[-1:] for name, column in out.items()}

    def profile(self) -> tuple[np.ndarray, np.ndarray]:
        """Node pressures along pipeline (N_L + 1) and bladder (N_0 + 1; Model 2: its
        single p) at the run's current time."""
        ffi, lib = _library()
        pipeline, bladder = np.empty(self._sizes[0]), np.empty(self._sizes[1])
        lib.pam_run_profile(self._handle, ffi.from_buffer("double[]", pipeline),
                            ffi.from_buffer("double[]", bladder))
        return pipeline, bladder

    def state(self) -> tuple[np.ndarray, float]:
        """The state vector at the run's time (the layout of docs/model.md, sections 5,
        6 and 13) and the valve's supply opening then, 0..1."""
        ffi, lib = _library()
        y = np.empty(self._nstates)
        area = ffi.new("double *")
        lib.pam_run_state(self._handle, ffi.from_buffer("double[]", y), area)
        return y, float(area[0])

    def set_input(self, name: str, value: float) -> None:
        """Sets input `name` (p_supply, duty) at the run's time, as a master sets it
        between two communication points; a changed value restarts the solver where
        it acts at once (duty is latched at the next period start)."""
        ffi, lib = _library()
        index = lib.pam_var_find(name.encode())
        msg = ffi.new("char[]", 256)
        if index < 0:
            raise CoreError(f"unknown input {name!r}")
        if lib.pam_run_set_input(self._handle, index, float(value), msg, 256):
            raise CoreError(ffi.string(msg).decode())

    def set_state(self, t: float, y: np.ndarray, area: float = 0.0) -> None:
        """Puts the run at (t, y) with the valve's supply opening `area` (it counts only
        with a switching time) and restarts the solver there, as an FMU state restore
        does; a PWM period starting at t latches the duty then."""
        ffi, lib = _library()
        state = np.ascontiguousarray(y, dtype=float)
        if state.shape != (self._nstates,):
            raise CoreError(f"the state has {state.size} values; the run has {self._nstates}")
        msg = ffi.new("char[]", 512)
        if lib.pam_run_set_state(self._handle, float(t), ffi.from_buffer("double[]", state),
                                 float(area), msg, 512):
            raise CoreError(ffi.string(msg).decode())

    def flow(self, t: float, y: np.ndarray, area: float, t_end: float
             ) -> tuple[np.ndarray, float]:
        """set_state(t, y, area), advance to t_end and state(): one period of a shooting
        method. Its buffers and their C pointers are made once per run: a scan calls
        this thousands of times, and the Python around the C call would cost as much as
        a short period's integration."""
        ffi, lib = _library()
        if self._flow is None:
            arrays = (np.empty(self._nstates), np.empty(1), np.empty(lib.pam_out_count()),
                      np.empty(self._nstates))
            self._flow = (arrays, tuple(ffi.from_buffer("double[]", a) for a in arrays),
                          ffi.new("double *"), ffi.new("int *"), ffi.new("char[]", 512))
        (start, stop, _, end), (c_start, c_stop, c_out, c_end), opening, done, msg = self._flow
        start[:] = y
        stop[0] = t_end
        if (lib.pam_run_set_state(self._handle, t, c_start, area, msg, 512)
                or lib.pam_run_advance(self._handle, c_stop, 1, c_out, done, msg, 512)):
            raise CoreError(ffi.string(msg).decode())
        lib.pam_run_state(self._handle, c_end, opening)
        return end.copy(), float(opening[0])

    @property
    def time(self) -> float:
        return float(_library()[1].pam_run_time(self._handle))

    @property
    def stats(self) -> Stats:
        ffi, lib = _library()
        raw = ffi.new("pam_stats *")
        lib.pam_run_stats(self._handle, raw)
        return _stats(raw)

    def close(self) -> None:
        ffi, lib = _library()
        if self._handle is not None:
            ffi.gc(self._handle, None)  # detach the collector's free, then free now
            lib.pam_run_free(self._handle)
            self._handle = None

    def __enter__(self) -> "Run":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def state_count(params: Mapping[str, float] | None) -> int:
    """The size of the state vector that params call for."""
    ffi, lib = _library()
    owner, par = _params(params or {})
    count = int(lib.pam_state_count(par))
    del owner
    return count


def linearise(params: Mapping[str, float] | None, t: float,
              y: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(y, ydot, J) of the C right-hand side at time t (from t0 = 0), at y or, if y is
    None, at the initial state; J is the analytic Jacobian."""
    ffi, lib = _library()
    owner, par = _params(params or {})
    n = lib.pam_state_count(par)
    y0 = np.empty(n)
    state = y0 if y is None else np.ascontiguousarray(y, dtype=float)
    ydot, jac = np.empty(n), np.empty((n, n))
    msg = ffi.new("char[]", 256)
    lib.pam_linearise(par, t, ffi.NULL, ffi.from_buffer("double[]", y0), ffi.NULL, ffi.NULL,
                      msg, 256)
    if lib.pam_linearise(par, t, ffi.from_buffer("double[]", state), ffi.NULL,
                         ffi.from_buffer("double[]", ydot), ffi.from_buffer("double[]", jac),
                         msg, 256) < 0:
        raise CoreError(ffi.string(msg).decode())
    del owner
    return state.copy(), ydot, jac
