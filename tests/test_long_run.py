"""The long run, the regimes' yardstick, must reach any end however many steps the
options cost per simulated second: the core allows a fixed number of steps between two
communication points, so the run must not ask for its whole length in one."""

from __future__ import annotations

import numpy as np
import pytest

from pam import core
from pam.regime import Settings
from pam.regime.long_run import PIECE, last_period


def test_a_long_run_advances_at_most_a_piece_at_a_time(monkeypatch: pytest.MonkeyPatch
                                                       ) -> None:
    asked: list[float] = []
    advance = core.Run.advance

    def recording(self: core.Run, t_out: np.ndarray) -> dict[str, np.ndarray]:
        asked.extend(float(t) for t in t_out)
        return advance(self, t_out)

    monkeypatch.setattr(core.Run, "advance", recording)
    end = 5.5 * PIECE
    result = last_period({"n": 40.0}, Settings(), end)
    gaps = np.diff([0.0, *asked])
    assert gaps.max() <= 1.5 * PIECE
    assert asked[-1] == pytest.approx(end, abs=1 / 40.0)
    assert result.periodic and result.amplitude > 0
