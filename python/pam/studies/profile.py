"""Pressure along the pipeline and the bladder over time (core.Run.profile), and its
space-time picture, in which the waves can be seen travelling and reflecting.

Position x runs from the valve (x = 0) along the pipeline to x = L, through the PAM
inlet orifice, and along the bladder to its closed end at x = L + L0. Each node is drawn
as the control volume it stands for (pam.model.reference.node_edges: half a segment at a
line's ends), the lumped bladder of Model 2 as one cell over the whole bladder.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pam.acoustics import line_modes
from pam.engine import core, params
from pam.model import reference


@dataclass(frozen=True)
class Profile:
    time: np.ndarray  # (T,)
    pipeline: np.ndarray  # (T, N_L + 1) node pressures, Pa
    bladder: np.ndarray  # (T, N_0 + 1), or (T, 1) for Model 2
    pS: np.ndarray  # (T,) valve outlet pressure
    p2: np.ndarray  # (T,) the output p2
    values: dict[str, float]  # the full parameter set

    @property
    def x_pipeline(self) -> np.ndarray:
        return reference.node_positions(0.0, self.values["L"], self.pipeline.shape[1])

    @property
    def x_bladder(self) -> np.ndarray:
        L, L0 = self.values["L"], self.values["L0"]
        return reference.node_positions(L, L0, self.bladder.shape[1])

    @property
    def x(self) -> np.ndarray:
        return np.concatenate([self.x_pipeline, self.x_bladder])

    @property
    def pressure(self) -> np.ndarray:
        """(T, nodes): pipeline nodes, then bladder nodes."""
        return np.hstack([self.pipeline, self.bladder])

    def x_edges(self) -> np.ndarray:
        """Cell edges: each node's control volume."""
        L, L0 = self.values["L"], self.values["L0"]
        return np.concatenate([reference.node_edges(0.0, L, self.pipeline.shape[1]),
                               reference.node_edges(L, L0, self.bladder.shape[1])[1:]])


def space_time(overrides: Mapping[str, float] | None, stop_time: float, step: float,
               rtol: float = 1e-6, start: float = 0.0) -> Profile:
    """Node pressures at start, start + step, ... up to stop_time (each a solver stop);
    the run itself starts at t = 0."""
    values = params.full(overrides)
    t = start + np.linspace(0.0, stop_time - start, int(round((stop_time - start) / step)) + 1)
    pipe, bladder, ps, p2 = [], [], np.empty(t.size), np.empty(t.size)
    with core.Run(overrides, rtol=rtol) as run:
        if start > 0:
            run.advance(np.array([0.0, start]))
        for i in range(t.size):
            out = run.advance(t[i:i + 1])
            ps[i], p2[i] = out["pS"][0], out["p2"][0]
            a, b = run.profile()
            pipe.append(a)
            bladder.append(b)
    return Profile(t, np.array(pipe), np.array(bladder), ps, p2, values)


def columns(profile: Profile) -> dict[str, np.ndarray]:
    """The CSV table: time, pS, p2, then every node pressure (Pa), pipeline first."""
    out = {"time": profile.time, "pS": profile.pS, "p2": profile.p2}
    out |= {f"pipeline_{j}": profile.pipeline[:, j] for j in range(profile.pipeline.shape[1])}
    out |= {f"bladder_{j}": profile.bladder[:, j] for j in range(profile.bladder.shape[1])}
    return out


def node_columns(profile: Profile) -> dict[str, np.ndarray]:
    """Where each node column of `columns` sits: line (1 pipeline, 2 bladder), j, x."""
    npipe, nbl = profile.pipeline.shape[1], profile.bladder.shape[1]
    return {"line": np.r_[np.ones(npipe), np.full(nbl, 2.0)],
            "node": np.r_[np.arange(npipe), np.arange(nbl)].astype(float),
            "x_m": profile.x}


def plot(profile: Profile, path: Path, title: str = "") -> None:
    """Pressure over (x, t) as coloured cells; beside it pS and p2 over time."""
    fig = Figure(figsize=(10, 6))
    FigureCanvasAgg(fig)
    grid = fig.add_gridspec(1, 2, width_ratios=(4, 1), wspace=0.05)
    ax = fig.add_subplot(grid[0, 0])
    side = fig.add_subplot(grid[0, 1], sharey=ax)
    t = profile.time
    t_edges = np.concatenate([[t[0]], (t[1:] + t[:-1]) / 2, [t[-1]]]) if t.size > 1 \
        else np.array([t[0], t[0] + 1e-6])
    mesh = ax.pcolormesh(profile.x_edges(), t_edges, profile.pressure * 1e-6,
                         shading="flat", cmap="viridis", rasterized=True)
    fig.colorbar(mesh, ax=side, label="pressure, MPa", fraction=0.25, pad=0.15)
    L, L0 = profile.values["L"], profile.values["L0"]
    ax.axvline(L, color="w", lw=1, ls="--")
    ax.text(L, t[-1], " PAM inlet orifice", color="w", va="top", fontsize=8)
    # a front leaving the valve at the first time drawn, at the small-signal speed
    a = line_modes.wave_speed(profile.values)
    reach = min(t[-1] - t[0], (L + L0) / a)
    ax.plot([0, a * reach], [t[0], t[0] + reach], color="w", lw=0.8, ls=":",
            label=f"x = a (t - {t[0]:g} s), a = {a:.0f} m/s")
    ax.legend(loc="lower right", fontsize=8, framealpha=0.5)
    ax.set_xlim(0, L + L0)
    ax.set_ylim(t_edges[0], t_edges[-1])
    ax.set_xlabel("x, m (pipeline 0..L, bladder L..L+L0)")
    ax.set_ylabel("time, s")
    ax.set_title(title or "pressure along pipeline and bladder", fontsize=10)
    side.plot(profile.pS * 1e-6, t, lw=0.8, label="pS")
    side.plot(profile.p2 * 1e-6, t, lw=0.8, label="p2")
    side.set_xlabel("MPa")
    side.legend(loc="upper right", fontsize=8)
    side.tick_params(labelleft=False)
    side.grid(alpha=0.3)
    fig.savefig(path, dpi=120, format="png", bbox_inches="tight")
