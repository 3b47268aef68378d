"""The paper's criteria, with no model: when a run counts as periodic and what its
amplitude is (periods), and the divergence of Model 1 from Model 2, the undesirable
points of a scan and their bands (divergence); docs/model.md, section 10.

May import no other pam subpackage: it works on sampled periods and the results of
runs, whichever engine or regime produced them.
"""

from pam.criteria.divergence import (
    MAX_DIVERGENCE,
    Comparison,
    bands,
    divergence,
    nearest_acceptable,
    regime_columns,
)
from pam.criteria.periods import (
    NEAR_ZERO_FRACTION,
    Periodic,
    Repeating,
    RepeatRule,
    period_amplitudes,
    period_bounds,
    periodic_amplitude,
)

__all__ = ["MAX_DIVERGENCE", "NEAR_ZERO_FRACTION", "Comparison", "Periodic", "RepeatRule",
           "Repeating", "bands", "divergence", "nearest_acceptable", "period_amplitudes",
           "period_bounds", "periodic_amplitude", "regime_columns"]
