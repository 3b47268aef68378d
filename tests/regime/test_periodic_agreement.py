"""The full 200-point scans at the Fig. 4b geometry, both models, square and sine: the
shooting amplitudes agree with runs simulated to 10 s within 0.5 % and give the same
verdicts. A few minutes on two cores (python -m tools.docs.periodic makes the same
comparison for docs/periodic.md); the paper's cases and single points run fast in
tests/regime/test_periodic.py."""

import numpy as np
import pytest

from pam.engine import Executor
from pam.regime import Settings, long_comparisons
from pam.studies import compare_many, scan_pairs

N_VALUES = [float(v) for v in np.linspace(5, 200, 200)]


# the sine at rtol 1e-8, as docs/reproduction.md scans it: at 1e-6 the core's noise on
# p2 is as large as Model 1's amplitude above 90 Hz, for every regime alike
@pytest.mark.slow
@pytest.mark.parametrize(("base", "rtol"), [({}, 1e-6), ({"waveform": 2}, 1e-8)],
                         ids=["square", "sine"])
def test_the_scan_agrees_with_ten_second_runs(base, rtol):
    pairs = scan_pairs(base, "n", N_VALUES)
    where = Executor(2, progress=False)
    shot = compare_many(pairs, Settings(regime="periodic", rtol=rtol), where, along="n")
    long = long_comparisons(pairs, Settings(rtol=rtol), where)
    for s, g in zip(shot, long, strict=True):
        # within 0.5 % of the 10 s run, or of what that run itself changes from one
        # period to the next where it does not repeat (Model 1's 10-50 Pa above 140 Hz
        # with the sine: its samples carry the integrator's noise)
        for mine, ref in ((s.a, g.a), (s.b, g.b)):
            assert mine.amplitude == pytest.approx(ref.amplitude,
                                                   rel=5e-3 + max(ref.residual - 5e-3, 0))
        assert s.undesirable() == g.undesirable()
        assert not s.flags
