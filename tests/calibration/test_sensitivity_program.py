"""The benchmark's forward sensitivities by CVODES (bench/sensitivities.c, which
bench/sensitivities.py times against the fit's finite differences) are right: without
sensitivities the program's p2 is the core's to the bit (the same scaled variables,
tolerances, stops and restarts); its dp2/dNAME columns agree with Richardson-extrapolated
central differences of core runs at rtol 1e-12 on the calibration tests' two open-loop
rigs; the supply orifice's d and zeta, which enter only as d^2/sqrt(zeta), give collinear
columns; and a parameter that moves the model's discontinuities is refused."""

import subprocess

import numpy as np
import pytest
from support.checkout import BUILD

from pam import calibration as cal

PROGRAM = BUILD / "bench" / "pam_sensitivities"
END, RATE, STEP_AT = 0.4, 1e3, 0.2  # s, Hz, s: a short trace with the duty's step
TIME = np.arange(round(END * RATE) + 1) / RATE
RIGS = {
    "model1-zeta-d1": ({"model": 1}, {"zeta": 30.0, "d1": 0.007}),
    "model2-iso-C1-b1": ({"model": 2, "orifice_1": 2}, {"C_1": 2.5e-8, "b_1": 0.35}),
}
# the Richardson reference is good to a few 1e-7 here (its runs' own noise over the
# step), the fit's central differences at rtol 1e-10 to about 1e-5
AGREEMENT = 2e-6


def run(tmp_path, base, free, method, rtol=cal.RTOL):
    assert PROGRAM.is_file(), f"{PROGRAM} is missing: run scripts/setup.sh"
    args = [str(PROGRAM), f"rtol={rtol!r}", f"T={END!r}", f"rate={RATE!r}",
            f"at={STEP_AT!r}:duty=0.7", f"out={tmp_path / 'run'}", f"method={method}"]
    args += [f"p.{name}={value!r}" for name, value in base.items()]
    args += [f"free.{name}={value!r}" for name, value in free.items()]
    done = subprocess.run(args, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return np.loadtxt(tmp_path / f"run-{method}.txt")


def plant(base, rtol):
    duty = np.where(TIME < STEP_AT, 0.5, 0.7)
    return cal.OpenLoop(dict(base), cal.changes(TIME, {"duty": duty}), rtol=rtol)


def richardson(base, free):
    open_loop = plant(base, 1e-12)

    def central(name, h):
        up, down = {**free, name: free[name] * (1 + h)}, {**free, name: free[name] * (1 - h)}
        return ((open_loop.simulate(up, TIME)["p2"] - open_loop.simulate(down, TIME)["p2"])
                / (up[name] - down[name]))

    return np.column_stack([(4 * central(n, 1e-3) - central(n, 2e-3)) / 3 for n in free])


@pytest.mark.parametrize("name", RIGS)
def test_without_sensitivities_p2_is_the_cores_to_the_bit(tmp_path, name):
    base, free = RIGS[name]
    rows = run(tmp_path, base, free, "plain")
    assert np.array_equal(rows[:, 0], TIME)
    assert np.array_equal(rows[:, 1], plant(base, cal.RTOL).simulate(free, TIME)["p2"])


@pytest.mark.parametrize("method", ["simultaneous", "staggered"])
@pytest.mark.parametrize("name", RIGS)
def test_the_sensitivities_agree_with_extrapolated_differences(tmp_path, name, method):
    base, free = RIGS[name]
    columns = run(tmp_path, base, free, method)[:, 2:]
    reference = richardson(base, free)
    error = np.linalg.norm(columns - reference, axis=0) / np.linalg.norm(reference, axis=0)
    assert np.all(error < AGREEMENT), dict(zip(free, error, strict=True))


@pytest.mark.parametrize("method", ["simultaneous", "staggered"])
def test_d_and_zeta_give_collinear_columns(tmp_path, method):
    # dp2/dd = -4 (zeta/d) dp2/dzeta exactly; the fit's differences leave 1e-5 of the
    # d column unexplained, the integration at rtol 1e-10 near 1e-10
    zeta, d = run(tmp_path, {"model": 1}, {"zeta": 30.0, "d": 0.008}, method)[:, 2:].T
    a, b = zeta / np.linalg.norm(zeta), d / np.linalg.norm(d)
    assert np.linalg.norm(b - (a @ b) * a) < 1e-9
    assert a @ b < 0  # a wider orifice acts as a smaller loss coefficient


@pytest.mark.parametrize("free", [{"n": 40.0}, {"L": 2.0}])
def test_a_parameter_that_moves_the_discontinuities_is_refused(tmp_path, free):
    args = [str(PROGRAM), "rtol=1e-10", "T=0.1", "rate=1000", "method=staggered",
            *[f"free.{name}={value!r}" for name, value in free.items()]]
    done = subprocess.run(args, capture_output=True, text=True, timeout=60)
    assert done.returncode != 0
    assert f"free parameter {next(iter(free))} moves the model's discontinuities" in done.stderr
