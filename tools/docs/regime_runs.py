"""The periodic regime as the measured pages reach it where the physics is full (the
wall's memories, ISO 6358 orifices, valve stroke times): shooting from a cold start
one second in, without the subharmonic search, and a long run wherever shooting finds
no stable orbit of the PWM period within the residual gate; batches of pairs kept in a
pickle as they are done, so that an interrupted run of hours resumes. The ablation of
docs/validation.md (section 12) and the model-form study of docs/calibration.md use it.
"""

from __future__ import annotations

import pickle
import time
from collections.abc import Mapping
from pathlib import Path

from pam.criteria import Comparison, Periodic, RepeatRule
from pam.engine import Executor, map_ordered, params
from pam.orbits import Options
from pam.regime import LongJob, Settings, run_long
from pam.studies import compare_many

# s simulated where shooting finds no orbit: the slowest multiplier met with the wall
# memories, 0.98 per period, has decayed to 3e-4 by then at 100 Hz (1e-7 at 200 Hz),
# and the run's last two periods must still repeat to the rule's 0.5 % to count
FALLBACK = 4.0
# the widest line FALLBACK is set for: the slowest thermal term relaxes in R^2/(alpha*j0^2)
# (docs/model.md section 18.2), so a line twice as wide needs a run four times as long
# (fig6a/b's 40 mm bladder: 64 s, where 4 s would leave 78 % of its initial offset)
FALLBACK_D = 0.01
# an orbit whose sampled period ends this far from where it began (1e5 Pa, 1 m/s, max
# norm) is not taken: measured at level (c), 82-102 Hz, sides at or below 0.03 agreed with
# 4 s runs within 0.12 % in amplitude, while Anderson's step criterion had stopped on
# others at 0.18-28 that were 0.5-14 % off (a cold start far from the wall's thermal
# state, slow multipliers 0.97-0.99) or reported a subharmonic that the runs do not show
RESIDUAL_GATE = 0.03
COLD_START = 1.0  # s simulated before shooting starts cold (settings_for)


def fallback_seconds(pair: tuple[Mapping[str, float], Mapping[str, float]]) -> float:
    """FALLBACK, scaled with the square of the pair's widest line over FALLBACK_D."""
    widest = max(params.full(side)[name] for side in pair for name in ("D_L", "D0"))
    return FALLBACK * max(1.0, (widest / FALLBACK_D) ** 2)


def settings_for(regime: str) -> Settings:
    """The runs' settings. Shooting here starts cold from a second simulated (the map's
    section begins there) instead of from 3 periods, and does not search for
    subharmonics: measured at level (c), 96-102 Hz, Model 1, a chain started so
    converged at all 7 points in 79 s, within 0.2 % of 4 s runs, where from 3 periods
    every point failed, and each failure's subharmonic and cold retries cost minutes
    before the 4 s run that decides anyway (the wall's heat memory relaxes in 0.2 to
    1 s, the cold start's 3 periods leave it far from its orbit)."""
    if regime != "periodic":
        return Settings(regime=regime)
    return Settings(regime=regime, rule=RepeatRule(min_time=COLD_START),
                    shooting=Options(subharmonics=1))


def no_orbit(side: Periodic) -> bool:
    """A side that shooting did not settle as a stable orbit of the PWM period within
    RESIDUAL_GATE: the long run decides it."""
    return side.regime == "periodic" and (not side.periodic
                                          or side.residual > RESIDUAL_GATE)


def long_where_no_orbit(pairs: list, found: list[Comparison], settings: Settings,
                         where: Executor) -> list[Comparison]:
    """The periodic regime's points where shooting found no stable orbit, or one whose
    residual is above RESIDUAL_GATE, simulated for fallback_seconds instead (their regime
    column says so): with the wall memories the slowest multipliers reach 0.98 per
    period, and the map is too far from linear for Anderson at some frequencies; a long
    run settles where shooting does not."""
    jobs = {(i, k): LongJob(dict(pairs[i][k]), settings, fallback_seconds(pairs[i]))
            for i, c in enumerate(found) for k, side in enumerate((c.a, c.b))
            if no_orbit(side)}
    # only the sides without an orbit, the longest runs first so that none is left last
    order = sorted(jobs, key=lambda key: -jobs[key].end)
    again = dict(zip(order, map_ordered(run_long, [jobs[key] for key in order], where,
                                        "long runs where shooting found no orbit"),
                     strict=True))
    return [Comparison(again.get((i, 0), c.a), again.get((i, 1), c.b), c.near_zero)
            for i, c in enumerate(found)]


def compare_resumable(partial: Path, pairs: list, settings: Settings, where: Executor,
                      resume: bool, chunk: int, desc: str, along: str | None = None
                      ) -> tuple[list[Comparison], float]:
    """Every pair compared, `chunk` pairs at a time; the chunks done are kept in the
    pickle `partial` until all are, so that with `resume` an interrupted run of the same
    pairs and settings goes on from its last whole chunk (the full-option runs take
    hours). The comparisons and the wall time they took."""
    done: dict = pickle.loads(partial.read_bytes()) if resume and partial.exists() else {}
    if done.get("pairs") != pairs or done.get("settings") != settings:
        done = {"pairs": pairs, "settings": settings, "points": [], "wall_s": 0.0}
    while len(done["points"]) < len(pairs):
        began = time.perf_counter()
        part = pairs[len(done["points"]):len(done["points"]) + chunk]
        found = compare_many(part, settings, where,
                             f"{desc} from pair {len(done['points'])}", along=along)
        done["points"] += long_where_no_orbit(part, found, settings, where)
        done["wall_s"] += time.perf_counter() - began
        partial.write_bytes(pickle.dumps(done))
    return done["points"], done["wall_s"]
