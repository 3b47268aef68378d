"""Synthetic rigs: traces made by the FMUs with chosen parameter values (pam.fmu through
fmpy; the loop's three FMUs as one container FMU), sampled at 1 kHz with Gaussian noise
of 1 kPa (0.1 mm on the load's position) and a sensor offset, fitted through the core
from the FMUs' defaults. Over 20 fixed noise seeds every estimate lies within 3 standard
errors of the truth and the 95 % intervals cover it 17 to 20 times (a correct linearised
interval covers 19 times on average; 17 or more happens with probability 0.98)."""

import numpy as np
import pytest

from pam import calibration as cal

pytestmark = pytest.mark.slow

SEEDS = range(20)
DUTY = {"duty": ((0.0, 0.5), (1.0, 0.7))}  # a step halfway: two pressure levels
RIGS = {
    # Model 1 (the paper's): the supply orifice's resistance and the PAM inlet's diameter
    "model1-zeta-d1": (cal.Rig({"model": 1, "zeta": 30.0, "d1": 0.007}, commands=DUTY),
                       {"model": 1}, ("zeta", "d1", "p2.offset"), False),
    # Model 2 with an ISO 6358 inlet: its sonic conductance and critical pressure ratio
    "model2-iso-C1-b1": (cal.Rig({"model": 2, "orifice_1": 2, "C_1": 2.5e-8, "b_1": 0.35},
                                 commands=DUTY),
                         {"model": 2, "orifice_1": 2}, ("C_1", "b_1", "p2.offset"), False),
    # the closed loop: the load's damping, with both sensors' offsets
    "loop-damping": (cal.Rig({"c": 250.0}, loop=True), {}, ("c", "p2.offset", "x.offset"),
                     True),
}


@pytest.mark.parametrize("name", RIGS)
def test_the_intervals_cover_the_truth(name):
    rig, base, free_names, loop = RIGS[name]
    truth = {**rig.truth, **{f"{ch}.offset": v for ch, v in rig.offset.items()}}
    clean = cal.clean(rig)  # one run of the FMUs; the seeds add noise to it
    covered = dict.fromkeys(free_names, 0)
    worst = dict.fromkeys(free_names, 0.0)
    for seed in SEEDS:
        trace = cal.make_trace(cal.measured(rig, seed, clean))
        changes = cal.changes(trace.time, trace.inputs)
        plant = cal.ClosedLoop(base, changes) if loop else cal.OpenLoop(base, changes)
        free = cal.resolve(free_names, (plant.start, plant.limits), tuple(trace.channels))
        assert all(f.start != truth[f.name] for f in free)  # from the defaults, not the truth
        result = cal.fit(plant, trace, free, cal.Settings())
        assert result.solution.converged
        assert all(result.uncertainty.identifiable)
        for f, value, se in zip(free, result.solution.x, result.uncertainty.stderr,
                                strict=True):
            z = abs(value - truth[f.name]) / se
            worst[f.name] = max(worst[f.name], z)
            covered[f.name] += z <= 1.959963984540054
    print(name, "largest |error|/stderr", worst, "covered", covered)
    assert all(z < 3.0 for z in worst.values()), worst
    assert all(17 <= c <= 20 for c in covered.values()), covered


def test_an_exact_confounding_is_named_and_gets_no_error_bar():
    """The supply orifice's d and zeta enter the model only as d^2/sqrt(zeta): the data
    determine that combination, never the two apart."""
    rig = cal.Rig({"model": 2, "zeta": 30.0}, duration=0.5, commands=DUTY)
    trace = cal.make_trace(cal.measured(rig, 0))
    plant = cal.OpenLoop({"model": 2}, cal.changes(trace.time, trace.inputs))
    free = cal.resolve(("zeta", "d", "p2.offset"), (plant.start, plant.limits), ("p2",))
    result = cal.fit(plant, trace, free, cal.Settings())
    unc = result.uncertainty
    assert unc.identifiable == (False, False, True)
    assert np.isnan(unc.stderr[:2]).all() and np.isfinite(unc.stderr[2])
    assert unc.independence[:2].max() < 1e-4 < 1e-1 < unc.independence[2]
    # what they do determine, the orifice's coefficient, is the truth's
    d, zeta = result.estimates["d"], result.estimates["zeta"]
    assert d ** 2 / np.sqrt(zeta) == pytest.approx(0.008 ** 2 / np.sqrt(30.0), rel=2e-3)
    text = cal.table(result)
    assert text.count("not identifiable") == 2
