"""The closed loop's three units (those of pam.fmu, muscle.fmu and controller.fmu)
stepped in one process through the core library (c_src/core/pam_loop.c), by the scheme of
the loop's co-simulation runners (pam.loop.cosimulation): a fixed step, Jacobi, the start
values passed once. Its state is one vector that can be saved and restored, and a
stretch of steps is one call: what shooting on the loop's period map needs."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from pam.engine import core

UNITS = ("pam", "muscle", "controller")  # pam_api.h's PAM_LOOP_* order
TRACE = ("x", "duty", "p2", "F", "kappa", "v")  # a trace row after its time
DTYPE = np.dtype([("time", "f8")] + [(name, "f8") for name in TRACE])
_MSG = 512


class LoopCore:
    """One closed loop at t = 0, each unit with `unit_values` (unit -> {variable:
    value}, as pam.loop.system.Loop.unit_values gives them) over its defaults. Use it as
    a context manager, or close()."""

    def __init__(self, unit_values: Mapping[str, Mapping[str, float]], step: float,
                 rtol: float = 1e-6) -> None:
        ffi, lib = core.library()
        units, rows, values = [], [], []
        for unit, settings in unit_values.items():
            if unit not in UNITS:
                raise core.CoreError(f"unit {unit!r} is not one of {', '.join(UNITS)}")
            for name, value in settings.items():
                units.append(UNITS.index(unit))
                rows.append(_row(unit, name))
                values.append(float(value))
        msg = ffi.new("char[]", _MSG)
        handle = lib.pam_loop_create(len(values), ffi.new("int[]", units),
                                     ffi.new("int[]", rows), ffi.new("double[]", values),
                                     float(step), float(rtol), msg, _MSG)
        if handle == ffi.NULL:
            raise core.CoreError(ffi.string(msg).decode())
        self._handle = ffi.gc(handle, lib.pam_loop_free)
        offsets = ffi.new("int[]", len(UNITS))
        self.size = int(lib.pam_loop_state_size(self._handle, offsets))
        self.offsets = tuple(int(offsets[i]) for i in range(len(UNITS)))
        self.step = float(step)

    def __enter__(self) -> LoopCore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        ffi, lib = core.library()
        if self._handle is not None:
            ffi.gc(self._handle, None)  # detach the collector's free, then free now
            lib.pam_loop_free(self._handle)
            self._handle = None

    def advance(self, steps: int, keep: bool = True) -> np.ndarray | None:
        """`steps` communication steps; the trace after each (DTYPE), if `keep`."""
        if steps < 0:
            raise core.CoreError(f"steps = {steps} is not accepted: it must be >= 0")
        ffi, lib = core.library()
        rows = np.empty((steps, len(DTYPE))) if keep else None
        done = ffi.new("long *")
        msg = ffi.new("char[]", _MSG)
        buffer = ffi.from_buffer("double[]", rows) if keep else ffi.NULL
        if lib.pam_loop_advance(self._handle, int(steps), buffer, done, msg, _MSG):
            raise core.CoreError(ffi.string(msg).decode())
        return None if rows is None else rows.view(DTYPE).reshape(steps)

    def trajectory(self, steps: int) -> np.ndarray:
        """The trace of the current point, then of `steps` steps from it."""
        return np.concatenate([self.read(), self.advance(steps)])

    def set_input(self, unit: str, name: str, value: float) -> None:
        """Sets a unit's input that no other unit feeds (pam's p_supply) before the
        next step, as a master sets an unconnected input."""
        ffi, lib = core.library()
        row = _row(unit, name)
        msg = ffi.new("char[]", _MSG)
        if lib.pam_loop_set_input(self._handle, UNITS.index(unit), row, float(value), msg, _MSG):
            raise core.CoreError(f"{unit}.{name} = {value:g}: " + ffi.string(msg).decode())

    def read(self) -> np.ndarray:
        """The trace row of the current point."""
        ffi, lib = core.library()
        row = np.empty(len(DTYPE))
        lib.pam_loop_read(self._handle, ffi.from_buffer("double[]", row))
        return row.view(DTYPE)

    def save(self) -> np.ndarray:
        """The state (pam_api.h's layout: step index, passed values, the units')."""
        ffi, lib = core.library()
        state = np.empty(self.size)
        lib.pam_loop_save(self._handle, ffi.from_buffer("double[]", state))
        return state

    def restore(self, state: np.ndarray) -> None:
        ffi, lib = core.library()
        values = np.ascontiguousarray(state, dtype=float)
        if values.shape != (self.size,):
            raise core.CoreError(f"the state has {values.size} values; the loop has "
                                 f"{self.size}")
        msg = ffi.new("char[]", _MSG)
        if lib.pam_loop_restore(self._handle, ffi.from_buffer("double[]", values), msg, _MSG):
            raise core.CoreError("the loop's state is refused: " + ffi.string(msg).decode())


def _row(unit: str, name: str) -> int:
    """The row of a unit's variable in its table; CoreError naming what is unknown."""
    if unit not in UNITS:
        raise core.CoreError(f"unit {unit!r} is not one of {', '.join(UNITS)}")
    row = core.library()[1].pam_loop_var_find(UNITS.index(unit), name.encode())
    if row < 0:
        raise core.CoreError(f"{unit} has no variable {name!r}")
    return int(row)


def unit_variable(unit: str, name: str) -> dict[str, object]:
    """A loop unit's settable variable as its table has it: start, bounds, causality."""
    ffi, lib = core.library()
    info = ffi.new("pam_var_info *")
    lib.pam_loop_var_get(UNITS.index(unit), _row(unit, name), info)
    return {"name": name, "start": info.start, "min": info.min, "max": info.max,
            "min_open": bool(info.min_open),
            "causality": ("input", "parameter")[info.causality],
            "kind": ("Real", "Integer", "Boolean")[info.kind]}
