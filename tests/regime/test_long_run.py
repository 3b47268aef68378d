"""A run from rest must reach any end however many steps the options cost per simulated
second: the core allows a fixed number of steps between two communication points, so
neither the long run (the regimes' yardstick) nor the shooting's cold start may ask for
their whole length in one."""

from __future__ import annotations

import numpy as np
import pytest

from pam.engine import core, params
from pam.regime import Settings, last_period, start_time
from pam.regime.core_map import CoreMap


@pytest.fixture
def asked(monkeypatch: pytest.MonkeyPatch) -> list[float]:
    """Every communication point asked of a core run."""
    times: list[float] = []
    advance = core.Run.advance

    def recording(self: core.Run, t_out: np.ndarray) -> dict[str, np.ndarray]:
        times.extend(float(t) for t in t_out)
        return advance(self, t_out)

    monkeypatch.setattr(core.Run, "advance", recording)
    return times


def test_a_long_run_advances_at_most_a_piece_at_a_time(asked: list[float]) -> None:
    end = 5.5 * core.PIECE
    result = last_period({"n": 40.0}, Settings(), end)
    assert np.diff([0.0, *asked]).max() <= 1.5 * core.PIECE
    assert asked[-1] == pytest.approx(end, abs=1 / 40.0)
    assert result.periodic and result.amplitude > 0


def test_the_cold_start_advances_at_most_a_piece_at_a_time(asked: list[float]) -> None:
    values = params.full({"n": 40.0})
    cmap = CoreMap(values, Settings().rtol, start_time(values))
    try:
        end = 3.2 * core.PIECE
        z = cmap.transient(end)
    finally:
        cmap.close()
    assert np.diff([0.0, *asked]).max() <= 1.5 * core.PIECE
    assert asked[-1] == end and np.all(np.isfinite(z))


def test_advance_to_ends_where_one_advance_ends() -> None:
    values = {"n": 40.0, "N_L": 4.0}
    with core.Run(values) as pieces, core.Run(values) as whole:
        by_pieces = pieces.advance_to(2.6 * core.PIECE)
        at_once = whole.advance(np.array([2.6 * core.PIECE]))
    assert by_pieces["time"][0] == at_once["time"][0]
    assert by_pieces["p2"][0] == pytest.approx(at_once["p2"][0], rel=1e-4)
