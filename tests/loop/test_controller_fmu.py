"""controller.fmu's sampled law (docs/muscle.md, section 6): one sample per PWM period
start t0 + k/n, of the input as set for the communication step that starts at or
contains it; the duty clip(K_p*e + K_i*I, 0, 1), 0 inside the band; the integral with
its anti-windup; the output at a period start already that period's duty; and the grid
against pam.fmu's own duty latch."""

import math

import numpy as np
import pytest
from fmpy import read_model_description
from support.fmi_host import DISCARD, OK, Host
from support.fmus import unzipped

N = 40.0
DEFAULTS = {"x_target": 0.015, "K_p": 100.0, "K_i": 0.0, "band": 5e-4, "n": N}


def law(samples: list[float], par: dict) -> list[tuple[float, float, float]]:
    """The law written again from the docs: (duty, error, integral) after each sample."""
    out, integral = [], 0.0
    for x in samples:
        e = par["x_target"] - x
        if abs(e) <= par["band"]:
            duty = 0.0
        else:
            u = par["K_p"] * e + par["K_i"] * integral
            duty = min(1.0, max(0.0, u))
            if par["K_i"] != 0.0 and not ((u >= 1 and e > 0) or (u <= 0 and e < 0)):
                integral += e / par["n"]
        out.append((duty, e, integral))
    return out


@pytest.fixture(scope="module")
def md():
    return read_model_description(str(unzipped("controller") / "modelDescription.xml"))


@pytest.fixture
def new_host(md):
    hosts = []

    def make(**values) -> Host:
        hosts.append(Host(unzipped("controller"), md))
        if values is not None:
            hosts[-1].start(**values)
        return hosts[-1]
    yield make
    for h in hosts:
        h.close()


def drive(host, t0: float, step: float, xs: list[float]) -> list[list[float]]:
    """Sets x = xs[k] at each communication point t0 + k*step, reads the outputs there
    (after the input: the master's order), then steps; rows (t, duty, e, integral)."""
    rows = []
    for k, x in enumerate(xs):
        t = t0 + k * step
        assert host.set(x=x) == OK
        rows.append([t, *host.get(["duty", "e", "integral"])])
        assert host.call("doStep", t, step) == OK, host.errors()
    return rows


def ramp(count: int) -> list[float]:
    """From below the target to above it, with a stretch inside the band."""
    return [0.02 * k / count for k in range(count)]


@pytest.mark.parametrize("par", [DEFAULTS, {**DEFAULTS, "K_i": 2000.0},
                                 {**DEFAULTS, "K_p": 20.0, "K_i": 500.0, "band": 0.0}],
                         ids=["P", "PI", "PI-no-band"])
def test_steps_on_the_pwm_grid_sample_the_input_set_at_each_period_start(new_host, par):
    """Four steps per period: the duty changes only at period starts, to the law's value
    for the input set there, and is shown there already."""
    xs = ramp(160)
    rows = drive(new_host(**par), 0.0, 1 / (4 * N), xs)
    expected = law(xs[::4], par)
    for k, row in enumerate(rows):
        duty, e, integral = expected[k // 4]
        assert row[1:] == pytest.approx([duty, e, integral], rel=1e-12, abs=1e-15), (k, row)
    duties = [d for d, _, _ in expected]
    assert 0.0 in duties and 1.0 in duties and any(0 < d < 1 for d in duties)


def test_a_sample_inside_a_step_reads_the_input_set_at_the_step_start(new_host):
    """Steps of 0.7 periods: each sample falls inside a step (or at its start) and reads
    the input of that step; a sample at a step's end waits for the next step."""
    step = 0.7 / N
    xs = ramp(100)
    host = new_host(**DEFAULTS)
    rows = drive(host, 0.0, step, xs)
    samples = []
    for k in range(math.ceil(len(xs) * 0.7)):
        t_k = k / N
        j = math.floor(t_k / step + 1e-9)  # the step that starts at or contains t_k
        samples.append(xs[j])
    expected = law(samples, DEFAULTS)
    for j, row in enumerate(rows):
        last = math.floor(j * step * N + 1e-9)  # the period in force at the step start
        assert row[1] == pytest.approx(expected[last][0], rel=1e-12), (j, row)


def test_the_output_at_a_period_start_follows_the_input_set_there(new_host):
    host = new_host(**DEFAULTS)
    assert host.set(x=0.0) == OK
    assert host.get(["duty"]) == [1.0]  # at t0, a period start: e = 15 mm
    assert host.set(x=0.012) == OK
    assert host.get(["duty"]) == [pytest.approx(0.3)]
    assert host.call("doStep", 0.0, 0.01) == OK  # takes the sample with x = 12 mm
    assert host.set(x=0.0) == OK  # between period starts: the held duty
    assert host.get(["duty"]) == [pytest.approx(0.3)]
    assert host.call("doStep", 0.01, 0.015) == OK  # to t = 1/40, the next period start
    assert host.get(["duty"]) == [1.0]


def test_clipping_and_the_band(new_host):
    host = new_host(**DEFAULTS)
    for x, duty in [(-1.0, 1.0), (0.0, 1.0), (0.01, 0.5), (0.0146, 0.0), (0.0154, 0.0),
                    (0.015, 0.0), (0.0156, 0.0), (0.02, 0.0), (1.0, 0.0)]:
        assert host.set(x=x) == OK
        assert host.get(["duty"])[0] == pytest.approx(duty, abs=1e-12), x


def test_the_integral_waits_in_the_band_and_while_clipped(new_host):
    par = {**DEFAULTS, "K_p": 10.0, "K_i": 1000.0}
    host = new_host(**par)
    period = 1 / N
    # 5 mm below the target: the duty grows with the integral until it clips at 1
    rows = drive(host, 0.0, period, [0.010] * 12)
    integrals = [r[3] for r in rows]
    duties = [r[1] for r in rows]
    assert duties[0] == pytest.approx(0.05) and duties[-1] == 1.0
    clipped = duties.index(1.0)  # from this sample on, the error is not integrated
    assert np.all(np.diff(integrals[:clipped]) > 0)
    assert integrals[clipped:] == [integrals[clipped - 1]] * (len(rows) - clipped)
    # inside the band: duty 0, the integral frozen
    held = integrals[-1]
    rows = drive(host, 12 * period, period, [0.0148] * 4)
    assert [r[1] for r in rows] == [0.0] * 4 and [r[3] for r in rows] == [held] * 4
    # above the target: the integral unwinds while the duty is not clipped at 0
    rows = drive(host, 16 * period, period, [0.016] * 3)
    assert rows[0][1] > 0 and rows[-1][3] < held


def test_without_integral_action_the_integral_stays_zero(new_host):
    rows = drive(new_host(**DEFAULTS), 0.0, 1 / N, ramp(40))
    assert [r[3] for r in rows] == [0.0] * 40


@pytest.mark.parametrize(("t0", "n"), [(0.0, 40.0), (0.3, 33.0), (-1.0, 7.5), (1e4, 100.0)])
def test_the_grid_is_t0_plus_k_over_n(new_host, md, t0, n):
    """The duty changes where the period starts are, counted from the start time."""
    host = Host(unzipped("controller"), md)
    assert host.set(n=n, K_p=100.0, band=0.0) == OK
    host.fmu.setupExperiment(startTime=t0)
    host.fmu.enterInitializationMode()
    host.fmu.exitInitializationMode()
    step = 1 / (8 * n)
    xs = [0.015 - 0.0001 * k for k in range(64)]
    rows = drive(host, t0, step, xs)
    changes = [rows[k][0] for k in range(1, 64) if rows[k][1] != rows[k - 1][1]]
    assert changes == pytest.approx([t0 + j / n for j in range(1, 8)], abs=1e-9 * max(1, t0))
    host.close()


def test_pam_fmu_latches_the_duty_the_controller_sets(md):
    """The loop's two ends share one grid: with the controller's duty handed to pam.fmu
    at every communication point, pam.fmu's square valve is open from each period start
    for the controller's duty of that period."""
    pam_md = read_model_description(str(unzipped("pam") / "modelDescription.xml"))
    pam, ctrl = Host(unzipped("pam"), pam_md), Host(unzipped("controller"), md)
    n, step = 25.0, 1 / (25.0 * 10)
    pam.start(n=n)
    ctrl.start(n=n, K_p=60.0)
    xs = [0.0002 * k for k in range(100)]  # a lift the duty follows down
    duty_of_period, open_at = {}, []
    for k, x in enumerate(xs):
        t = k * step
        assert ctrl.set(x=x) == OK
        duty = ctrl.get(["duty"])[0]
        assert pam.set(duty=duty) == OK
        if k % 10 == 0:
            duty_of_period[k // 10] = duty
        assert pam.call("doStep", t, step) == OK and ctrl.call("doStep", t, step) == OK
        open_at.append((t + step, pam.get(["pS"])[0] > 0.5e6 - 1.0))
    assert len(set(duty_of_period.values())) > 3
    for t, is_open in open_at:
        period = math.floor(t * n + 1e-9)
        if period in duty_of_period and abs(t * n - round(t * n)) > 1e-9:
            assert is_open == ((t * n - period) < duty_of_period[period]), (t, is_open)
    pam.close()
    ctrl.close()


def test_a_step_too_long_to_sample_fails_without_moving(new_host):
    host = new_host(**DEFAULTS)
    assert host.call("doStep", 0.0, 1e5) == DISCARD
    assert any("spans 4000000 PWM periods" in m for m in host.errors()), host.messages


# -- FMU states: the law's primary data


def test_a_restored_state_repeats_the_run(new_host):
    par = {**DEFAULTS, "K_i": 1500.0}
    host = new_host(**par)
    drive(host, 0.0, 0.01, ramp(30))
    state = host.fmu.getFMUstate()
    first = drive(host, 0.3, 0.01, ramp(30)[::-1])
    host.fmu.setFMUstate(state)
    again = drive(host, 0.3, 0.01, ramp(30)[::-1])
    assert first == again
    blob = host.fmu.serializeFMUstate(state)
    other = new_host()  # never initialized: the state brings everything
    other.fmu.setFMUstate(other.fmu.deSerializeFMUstate(blob))
    assert drive(other, 0.3, 0.01, ramp(30)[::-1]) == first
    host.fmu.freeFMUstate(state)
