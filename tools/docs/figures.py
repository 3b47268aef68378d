"""The canvas the families draw their figures on: matplotlib's Agg, without pyplot, so
that rendering needs no display and keeps no global figure state."""

from __future__ import annotations

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure


def canvas(width: float, height: float) -> Figure:
    """An empty figure of `width` x `height` inches on its own Agg canvas."""
    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    return fig
