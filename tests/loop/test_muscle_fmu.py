"""muscle.fmu's physics (docs/muscle.md): the force law against the DMSP-10-250 force
map it was fitted to and against its own stated properties, the static balance of a
load at rest (the pull equals M g), the end stops, and the whole trajectory against an
independent integration of the documented equations by scipy."""

import math
import subprocess

import numpy as np
import pytest
from fmpy import read_model_description
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from support.checkout import TESTS
from support.fmi_host import OK, Host
from support.fmus import BUILD, unzipped

DATA = TESTS / "data" / "muscle" / "dmsp10_250_force_map.csv"
P_A, L_N, G = 0.098e6, 0.25, 9.81
DEFAULTS = {"M": 5.0, "c": 100.0, "kappa_max": 0.25, "D0": 0.01, "alpha0": 0.3808,
            "epsilon": 1.114, "F_e0": 40.2, "F_e1": 147.3, "kappa_e": 0.02366,
            "k_stop": 1e6, "c_stop": 4e3}
FORCE_ROUNDING, STOP_ROUNDING = 1.0, 1e-5  # muscle_law.h


# -- the documented equations, written again from docs/muscle.md

def rounded_max0(f: float, w: float) -> float:
    if f <= 0:
        return 0.0
    if f >= w:
        return f
    r = f / w
    return f * r * (2 - r)


def rounded_slope(f: float, w: float) -> float:
    return 0.0 if f <= 0 else 1.0 if f >= w else (f / w) * (4 - 3 * f / w)


def pull(p_gauge: float, kappa: float, par: dict = DEFAULTS) -> float:
    t, s = math.tan(par["alpha0"]), math.sin(par["alpha0"])
    a, b = 3 / t**2, 1 / s**2
    braid = math.pi * par["D0"] ** 2 / 4 * (a * (1 - par["epsilon"] * kappa) ** 2 - b)
    if kappa >= 0:
        elastic = par["F_e0"] + par["F_e1"] * (1 - math.exp(-kappa / par["kappa_e"]))
    else:
        elastic = par["F_e0"] + par["F_e1"] * kappa / par["kappa_e"]
    return rounded_max0(p_gauge * braid - elastic, FORCE_ROUNDING)


def stop_push(depth: float, rate: float, par: dict = DEFAULTS) -> float:
    spring = par["k_stop"] * rounded_max0(depth, STOP_ROUNDING)
    damper = par["c_stop"] * rounded_slope(depth, STOP_ROUNDING) * rate
    return rounded_max0(spring + damper, FORCE_ROUNDING)


def reference(p_of_t, x0: float, t_end: float, par: dict = DEFAULTS, points=None):
    x_max = par["kappa_max"] * L_N

    def rhs(t, y):
        x, v = y
        force = pull(p_of_t(t) - P_A, x / L_N, par) + stop_push(-x, -v, par) \
            - stop_push(x - x_max, v, par)
        return [v, (force - par["c"] * v) / par["M"] - G]
    return solve_ivp(rhs, (0.0, t_end), [x0, 0.0], method="Radau", rtol=1e-10,
                     atol=[1e-12, 1e-10], t_eval=points, max_step=1e-3)


# -- the FMU

@pytest.fixture(scope="module")
def md():
    return read_model_description(str(unzipped("muscle") / "modelDescription.xml"))


@pytest.fixture
def host(md):
    h = Host(unzipped("muscle"), md)
    yield h
    h.close()


OUTPUTS = ("x", "F", "v", "kappa", "F_stop")


def run(host, values: dict, t_end: float, step: float, tolerance=1e-8, inputs=None):
    """Rows (t, x, F, v, kappa, F_stop) after each step; inputs(t) gives p at each
    communication point."""
    host.start(tolerance=tolerance, **values)
    rows, n = [], round(t_end / step)
    for k in range(n):
        if inputs:
            assert host.set(p=inputs(k * step)) == OK
        assert host.call("doStep", k * step, step) == OK, host.errors()
        rows.append([(k + 1) * step, *host.get(OUTPUTS)])
    return np.array(rows)


def start_pull(host, p_gauge: float, x: float, **values) -> float:
    host.start(p=P_A + p_gauge, x_start=x, **values)
    return host.get(["F"])[0]


def measured_map():
    lines = [line for line in DATA.read_text().splitlines() if not line.startswith("#")]
    lengths = [float(x) for x in lines[0].split(",")[1:]]
    rows = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    return np.array(lengths), rows[:, 0], rows[:, 1:]


def test_force_law_reproduces_the_measured_map(md):
    """The defaults were fitted to Martens and Boblan's map: at most 10.4 N (1.9 % of
    its largest force) anywhere, 2.6 N root mean square."""
    lengths, pressures, forces = measured_map()
    model = np.zeros_like(forces)
    for i, p in enumerate(pressures):
        for j, length in enumerate(lengths):
            h = Host(unzipped("muscle"), md)
            model[i, j] = start_pull(h, p, L_N - length)
            h.close()
    error = model - forces
    assert np.max(np.abs(error)) <= 10.5, np.round(error, 1)
    assert math.sqrt(np.mean(error**2)) <= 2.6
    # where the muscle was measured slack, the law is slack or nearly so
    assert np.all(model[forces == 0] <= 10.5)


def test_the_fmu_computes_the_documented_law(md):
    for p_gauge in (0.0, 0.5e5, 2e5, 4e5, 6e5, 8e5):
        for kappa in (0.0, 0.01, 0.05, 0.1, 0.18, 0.25):
            h = Host(unzipped("muscle"), md)
            assert start_pull(h, p_gauge, kappa * L_N) == pytest.approx(
                pull(p_gauge, kappa), rel=1e-12, abs=1e-9), (p_gauge, kappa)
            h.close()


def test_the_law_is_a_muscle_s():
    """No push, nothing at zero gauge pressure, less pull with more contraction and
    more with more pressure (a stable equilibrium under a load), and Festo's shape:
    about 500 N at 6 bar and full length, nothing left near 20 % contraction."""
    kappas = np.linspace(0.0, 0.25, 251)
    for p_gauge in np.linspace(0.0, 8e5, 33):
        values = np.array([pull(p_gauge, k) for k in kappas])
        assert np.all(values >= 0)
        assert np.all(np.diff(values) <= 0)
    for kappa in kappas:
        values = np.array([pull(p, kappa) for p in np.linspace(0.0, 8e5, 81)])
        assert np.all(np.diff(values) >= 0)
    assert all(pull(0.0, k) == 0.0 for k in kappas)
    assert 480 < pull(6e5, 0.0) < 520
    assert pull(6e5, 0.21) == 0.0 and pull(6e5, 0.19) > 0.0


@pytest.mark.parametrize(("p_gauge", "mass"), [(2e5, 5.0), (3e5, 5.0), (4e5, 5.0),
                                               (5e5, 10.0), (6e5, 20.0)])
def test_a_load_at_rest_is_held_by_a_pull_of_m_g(host, p_gauge, mass):
    """The static check: at a constant pressure the damped load comes to rest where the
    muscle's pull equals its weight, inside the stroke, with the stops idle (damped
    harder than the default, so that 4 s bring any load to rest)."""
    r = run(host, {"p": P_A + p_gauge, "M": mass, "c": 400.0}, 4.0, 1e-2)
    t, x, F, v, kappa, F_stop = r[-1]
    assert abs(v) < 1e-9
    assert F == pytest.approx(mass * G, rel=1e-7)
    assert F_stop == 0.0 and 0.0 < x < 0.25 * L_N
    assert kappa == pytest.approx(x / L_N, rel=1e-15)
    # the very contraction at which the documented law pulls M g
    expected = brentq(lambda k: pull(p_gauge, k) - mass * G, 0.0, 0.25, xtol=1e-14)
    assert x == pytest.approx(expected * L_N, rel=1e-6)


def test_without_pressure_the_load_rests_on_the_lower_stop(host):
    """The stop holds M g at a depth of M g/k_stop: 0.05 mm with the defaults."""
    r = run(host, {}, 1.0, 1e-2)
    t, x, F, v, kappa, F_stop = r[-1]
    assert F == 0.0
    assert F_stop == pytest.approx(5.0 * G, rel=1e-9)
    assert x == pytest.approx(-5.0 * G / 1e6, rel=1e-6)


def test_a_strong_pull_rests_against_the_upper_stop(host):
    """8 bar on a light load with a stop at 15 %: the stop takes what the weight does
    not, just beyond x_max."""
    values = {"p": P_A + 8e5, "M": 0.5, "kappa_max": 0.15}
    r = run(host, values, 1.0, 1e-2)
    t, x, F, v, kappa, F_stop = r[-1]
    x_max = 0.15 * L_N
    assert F > 10 * 0.5 * G  # the muscle would contract further
    assert F_stop == pytest.approx(-(F - 0.5 * G), rel=1e-7)
    assert x == pytest.approx(x_max + (F - 0.5 * G) / 1e6, rel=1e-9)
    assert np.max(r[:, 1]) < x_max + 2e-3  # the impact at the stop stays shallow


def test_a_dropped_load_lands_on_the_lower_stop_and_stays(host):
    """Released at the top without pressure: it falls a full stroke at nearly its
    terminal speed M g/c = 0.49 m/s, and comes to rest in the stop without bouncing off
    the solver."""
    r = run(host, {"x_start": 0.25 * L_N}, 0.6, 1e-3)
    assert np.min(r[:, 1]) > -1e-3
    assert np.min(r[:, 3]) < -0.45  # it did fall
    t, x, F, v, kappa, F_stop = r[-1]
    assert x == pytest.approx(-5.0 * G / 1e6, rel=1e-4)
    assert abs(v) < 1e-6


def test_steps_do_not_change_the_trajectory(md):
    """A communication step of 10 ms or 1 ms ends at the same states: inputs held
    constant, the steps only stop the solver."""
    coarse, fine = (Host(unzipped("muscle"), md) for _ in range(2))
    values = {"x_start": 0.2 * L_N, "p": P_A + 3e5}
    a = run(coarse, values, 0.5, 1e-2)
    b = run(fine, values, 0.5, 1e-3)[9::10]
    np.testing.assert_allclose(a[:, 1], b[:, 1], rtol=0, atol=1e-8)
    coarse.close()
    fine.close()


def pressure_steps(t: float) -> float:
    """2 bar, then 5, then nothing: a lift, a higher lift, a drop onto the stop."""
    return P_A + (2e5 if t < 0.3 else 5e5 if t < 0.6 else 0.0)


def test_the_trajectory_agrees_with_scipy(host):
    step = 1e-3
    r = run(host, {}, 0.9, step, tolerance=1e-9, inputs=pressure_steps)
    ref = reference(pressure_steps, 0.0, 0.9, points=r[:, 0])
    assert ref.success
    # the held input jumps exactly at communication points, which scipy's max_step and
    # tolerance resolve; both then integrate the same smooth equations
    np.testing.assert_allclose(r[:, 1], ref.y[0], rtol=0, atol=2e-7)
    assert np.max(r[:, 1]) > 0.03 and np.min(r[:, 1]) < 0  # lifted, then dropped


def test_analytic_jacobian_matches_differences():
    """tests/c/muscle_jacobian.c: the Jacobian CVODE uses against the right-hand side."""
    program = BUILD / "muscle_jacobian"
    assert program.is_file(), f"{program} is missing: build with `cmake --build build`"
    done = subprocess.run([str(program)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and "all checks passed" in done.stdout, done.stdout[-3000:]


def test_a_pressure_change_restarts_the_solver_and_is_logged(md):
    h = Host(unzipped("muscle"), md, logging_on=True)
    h.start()
    assert h.call("doStep", 0.0, 1e-3) == OK
    assert h.set(p=P_A + 3e5) == OK
    assert h.call("doStep", 1e-3, 1e-3) == OK
    events = [m for s, c, m in h.messages if c == "logEvents"]
    assert any("inputs changed, solver restarted" in m for m in events), h.messages
    h.close()
