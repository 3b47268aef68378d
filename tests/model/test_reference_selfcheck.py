"""Self-checks of the scipy reference (pam.model.reference) against docs/model.md alone.

Each test can fail on a wrong equation, a wrong restart or a wrong output rule; none
compares with the C code. Horizons are short wherever the property allows; the long
checks are marked slow.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import scipy.integrate

import pam.model.reference as ref
from pam.model import PAPER_CASES, simulate_reference
from pam.model.reference import DEFAULTS, breakpoints, friction, orifice

# Slow tier (the long self-checks of the scipy reference).
pytestmark = pytest.mark.slow

RT = DEFAULTS["R"] * DEFAULTS["T_S"]
P_SUPPLY = DEFAULTS["p_supply"]
FIG4B = PAPER_CASES["fig4b"]
T_HALF = np.linspace(0.0, 0.5, 501)


def _volumes(prm: dict[str, float]) -> tuple[float, float]:
    q = {**DEFAULTS, **prm}
    return (math.pi * q["D_L"] ** 2 / 4 * q["L"], math.pi * q["D0"] ** 2 / 4 * q["L0"])


@pytest.fixture(scope="module")
def fig4b_runs() -> dict[tuple[int, str], dict[str, np.ndarray]]:
    """Fig. 4b sine over 0.5 s: baseline, dp_reg halved, rtol 1e-9; both models."""
    out = {}
    for model in (1, 2):
        prm = {**FIG4B, "model": model}
        out[model, "base"] = simulate_reference(prm, T_HALF)
        out[model, "half_dp"] = simulate_reference({**prm, "dp_reg": 50.0}, T_HALF)
        out[model, "rtol9"] = simulate_reference(prm, T_HALF, rtol=1e-9)
    return out


# ------------------------------------------------------------ section 5/6 invariants
@pytest.mark.parametrize("extra", [
    {"waveform": 2},
    {"waveform": 1, "duty": 0.3},
    {"waveform": 1, "duty": 0.7, "G_from_mL": 1},
    {"waveform": 2, "friction": 2, "p_init": 2e5},
])
def test_model1_mass_invariants(extra: dict[str, float]) -> None:
    prm = {"model": 1, **extra}
    r = simulate_reference(prm, np.linspace(0.0, 0.1, 201))
    VL, V0 = _volumes(prm)
    mL_inv = (r["p12"] + r["p22"]) * VL / (2 * RT)
    m_inv = (r["p1"] + r["p2_state"]) * V0 / (2 * RT)
    assert np.max(np.abs(r["mL"] / mL_inv - 1)) < 1e-9
    assert np.max(np.abs(r["m"] / m_inv - 1)) < 1e-9
    # The run must actually move mass, or the check would be empty.
    assert np.ptp(r["m"]) > 0.1 * r["m"][0]


@pytest.mark.parametrize("lumped_factor", [1.0, 2.0])
def test_model2_mass_invariants(lumped_factor: float) -> None:
    prm = {"model": 2, "waveform": 1, "duty": 0.6, "lumped_factor": lumped_factor}
    r = simulate_reference(prm, np.linspace(0.0, 0.1, 201))
    VL, V0 = _volumes(prm)
    dm = r["m"] - r["m"][0]
    dm_inv = (r["p2"] - r["p2"][0]) * V0 / (lumped_factor * RT)   # eq. 28, sec. 12.4
    assert np.max(np.abs(dm - dm_inv)) < 1e-9 * r["m"].max()
    assert np.ptp(dm) > 0.1 * r["m"][0]
    mL_inv = (r["p12"] + r["p22"]) * VL / (2 * RT)
    assert np.max(np.abs(r["mL"] / mL_inv - 1)) < 1e-9
    # Section 6: the locals p1 and v0 of Model 2 read p and 0.
    assert np.array_equal(r["p1"], r["p2"]) and not np.any(r["v0"])


def test_named_masses_are_the_mass_states() -> None:
    """The harness counts gas from node pressures with these (pam.studies.validation);
    here they meet the reference's own mass states: Model 1's two half-volume nodes per line, and
    Model 2's lumped bladder with its factor."""
    t = np.linspace(0.0, 0.05, 26)
    prm = {"model": 1, "waveform": 2}
    r, p = simulate_reference(prm, t), ref.full_params(prm)
    for mass, nodes, length, diameter in (("mL", ("p12", "p22"), "L", "D_L"),
                                          ("m", ("p1", "p2_state"), "L0", "D0")):
        counted = [ref.line_mass(np.array(pair), p[length], p[diameter], p)
                   for pair in zip(r[nodes[0]], r[nodes[1]], strict=True)]
        np.testing.assert_allclose(counted, r[mass], rtol=1e-9, err_msg=mass)
    prm = {"model": 2, "waveform": 2, "lumped_factor": 2.0}
    r, p = simulate_reference(prm, t), ref.full_params(prm)
    counted = [ref.lumped_bladder_mass(x, p) for x in r["p2"]]
    np.testing.assert_allclose(counted, r["m"], rtol=1e-9)
    assert np.ptp(r["m"]) > 0.1 * r["m"][0]
    # a segmented line: a segment per node, half of one at each end, the line in total
    assert ref.node_shares(5).tolist() == [0.125, 0.25, 0.25, 0.25, 0.125]
    edges = ref.node_edges(1.0, 2.0, 5)
    assert edges[0] == 1.0 and edges[-1] == 3.0
    np.testing.assert_allclose(np.diff(edges), 2.0 * ref.node_shares(5), rtol=1e-15)
    np.testing.assert_allclose(ref.node_positions(1.0, 2.0, 5), [1.0, 1.5, 2.0, 2.5, 3.0])


# ------------------------------------------------------------ limiting regimes
@pytest.mark.parametrize("model", [1, 2])
def test_duty0_square_stays_at_ambient(model: int) -> None:
    p_A = DEFAULTS["p_A"]
    r = simulate_reference({"model": model, "waveform": 1, "duty": 0.0, "p_init": p_A},
                           np.linspace(0.0, 0.2, 41))
    for name in ("pS", "p12", "p22", "p1", "p2"):
        assert np.max(np.abs(r[name] - p_A)) < 1e-9 * p_A, name
    assert np.max(np.abs(r["v"])) < 1e-12 and np.max(np.abs(r["v0"])) < 1e-12


@pytest.mark.slow
@pytest.mark.parametrize("model", [1, 2])
def test_direct_converges_to_supply(model: int) -> None:
    # rtol 1e-9 (not 1e-10) keeps this 5 s run at a few seconds; it is still far
    # tighter than the 50 Pa asked for.
    t = np.linspace(0.0, 5.0, 5001)
    r = simulate_reference({"model": model, "waveform": 3}, t, rtol=1e-9)
    press = np.array([r[k] for k in ("p12", "p22", "p1", "p2")])
    err = np.max(np.abs(press - P_SUPPLY), axis=0)
    assert err[-1] < 1e-4 * P_SUPPLY
    assert abs(r["v"][-1]) < 1e-3 and abs(r["v0"][-1]) < 1e-3
    # Model 1's bladder mode rings down slowly (its velocity envelope is still
    # ~2e-3 m/s at 5 s), so also require real decay, not a lucky phase at t = 5 s.
    late, early = err[t > 4.0].max(), err[(t > 3.0) & (t <= 4.0)].max()
    assert late < 1e-4 * P_SUPPLY and late < 0.7 * early


# ------------------------------------------------------------ numerics
@pytest.mark.slow
@pytest.mark.parametrize("model", [1, 2])
def test_halving_dp_reg_changes_little(fig4b_runs: dict, model: int) -> None:
    d = np.abs(fig4b_runs[model, "half_dp"]["p2"] - fig4b_runs[model, "base"]["p2"])
    assert d.max() < 1e-3 * P_SUPPLY


@pytest.mark.slow
@pytest.mark.parametrize("model", [1, 2])
def test_rtol_converged(fig4b_runs: dict, model: int) -> None:
    d = np.abs(fig4b_runs[model, "rtol9"]["p2"] - fig4b_runs[model, "base"]["p2"])
    assert d.max() < 0.01   # Pa, against oscillations of tens of kPa
    assert np.ptp(fig4b_runs[model, "base"]["p2"][-41:]) > 1e4


def test_orifice_law_and_regularisation() -> None:
    beta, k, dpr = 3e-8, 1.4, 100.0
    kexp = (k - 1) / (2 * k)
    pa, pb = 3e5, 2e5
    assert orifice(pa, pb, beta, kexp, dpr) == pytest.approx(beta * math.sqrt(pa**2 - pb**2))
    # Backward flow carries (upstream/downstream)^((k-1)/(2k)) (eqs. 21, 27).
    assert orifice(pb, pa, beta, kexp, dpr) == pytest.approx(
        -beta * (pa / pb) ** kexp * math.sqrt(pa**2 - pb**2))
    # r(x) meets sqrt in value and slope at |pa - pb| = dp_reg, and is C1 through 0.
    h = 1e-3
    for edge in (dpr, -dpr):
        lo, hi = pb + edge - h, pb + edge + h
        exact = [beta * math.copysign(math.sqrt(abs(x**2 - pb**2)), x - pb)
                 * ((pb / x) ** kexp if x < pb else 1.0) for x in (lo, hi)]
        reg = [orifice(x, pb, beta, kexp, dpr) for x in (lo, hi)]
        assert reg[0] == pytest.approx(exact[0], rel=1e-6)
        assert reg[1] == pytest.approx(exact[1], rel=1e-6)
    s_plus = (orifice(pb + h, pb, beta, kexp, dpr) - orifice(pb, pb, beta, kexp, dpr)) / h
    s_minus = (orifice(pb, pb, beta, kexp, dpr) - orifice(pb - h, pb, beta, kexp, dpr)) / h
    assert orifice(pb, pb, beta, kexp, dpr) == 0.0
    assert s_plus == pytest.approx(s_minus, rel=1e-4)
    assert s_plus == pytest.approx(beta * 1.5 * 2 * pb / math.sqrt(2 * pb * dpr), rel=1e-4)


def test_reynolds_friction_is_continuous() -> None:
    mu, D, L, V = 1.81e-5, 0.01, 2.0, 1.0
    m = 5.0 * V            # rho = 5 kg/m^3
    for re in (2300.0, 4000.0):
        v = re * mu / (5.0 * D)
        lo = friction(m, V, L, D, v * (1 - 1e-9), 0.03, True, mu)
        hi = friction(m, V, L, D, v * (1 + 1e-9), 0.03, True, mu)
        assert lo == pytest.approx(hi, rel=1e-6)
    assert friction(m, V, L, D, 1e-9, 0.03, True, mu) == pytest.approx(
        32 * mu * L * 1e-9 / D**2)
    assert friction(m, V, L, D, -2.0, 0.03, False, mu) == pytest.approx(
        -0.03 * (L / D) * 5.0 * 4.0 / 2)


# ------------------------------------------------------------ section 8 breakpoints
def test_breakpoints_list() -> None:
    sq = {"waveform": 1, "duty": 0.3, "n": 40.0, "L": 1.0, "L0": 2.0}
    b = breakpoints(sq, 0.0, 0.1)
    edges = [j / 40 for j in range(1, 4)] + [(j + 0.3) / 40 for j in range(4)]
    assert np.array_equal(b, np.array(sorted(edges + [1 / 340, 2 / 340])))
    assert np.array_equal(breakpoints({**sq, "model": 2}, 0.0, 0.1),
                          np.array(sorted(edges + [1 / 340])))
    # L = L0: the two start-up switches are one event; sine and direct have no edges.
    assert np.array_equal(breakpoints({"waveform": 2}, 0.0, 1.0), [2 / 340])
    assert np.array_equal(breakpoints({"waveform": 3, "model": 2}, 0.0, 1.0), [2 / 340])
    for duty in (0.0, 1.0):
        assert np.array_equal(breakpoints({"waveform": 1, "duty": duty}, 0.0, 1.0),
                              [2 / 340])
    # Edges come from integer period indices: no drift after many periods.
    late = breakpoints({"waveform": 1, "duty": 0.5}, 0.0, 1000.0, t0=0.0)
    assert 39999 / 40 in late and (39999 + 0.5) / 40 in late and late.size == 80000
    # Relative to t0, exclusive of the interval's ends.
    shifted = breakpoints(sq, 0.7, 0.8)
    assert np.allclose(shifted, b + 0.7, rtol=0, atol=1e-15)


def test_output_rules_at_breakpoints() -> None:
    prm = {"model": 1, "waveform": 1, "duty": 0.5, "L0": 1.0}
    tb = 1.0 / 340
    t = np.array(sorted([0.0, 0.5 * tb, tb, 0.0125, 0.02, 0.025, 0.0375, 0.05]))
    r = simulate_reference(prm, t)
    # Eq. 23 / section 7: p2(t0) while t - t0 < L0/c, the state p2 from then on.
    assert r["p2"][1] == DEFAULTS["p_init"] and r["p2_state"][1] != DEFAULTS["p_init"]
    i = int(np.flatnonzero(t == tb)[0])
    assert r["p2"][i] == r["p2_state"][i]
    np.testing.assert_array_equal(r["F2"], math.pi * 0.01**2 / 4 * r["p2"])
    # Right-continuous valve: open at j/n, closed at (j + duty)/n.
    ps = dict(zip(t.tolist(), r["pS"].tolist(), strict=True))
    assert ps[0.025] == ps[0.05] == P_SUPPLY and ps[0.0125] == ps[0.0375] == DEFAULTS["p_A"]


def test_solver_restarts_at_every_breakpoint(monkeypatch: pytest.MonkeyPatch) -> None:
    spans: list[tuple[float, float]] = []
    outside: list[float] = []
    real = scipy.integrate.solve_ivp

    def spy(fun, t_span, y0, **kw):
        a, b = t_span
        spans.append((a, b))

        def f(t: float, y: np.ndarray) -> list[float]:
            if not a <= t <= b:
                outside.append(t)
            return fun(t, y)
        return real(f, t_span, y0, **kw)

    monkeypatch.setattr(scipy.integrate, "solve_ivp", spy)
    prm = {"model": 1, "waveform": 1, "duty": 0.3, "L": 1.0}
    t = np.linspace(0.0, 0.06, 7)
    simulate_reference(prm, t)
    knots = [0.0, *breakpoints(prm, 0.0, 0.06).tolist(), 0.06]
    assert spans == list(itertools.pairwise(knots)) and len(spans) == 8
    assert not outside      # no rhs evaluation ever strays across a breakpoint


def test_valve_pressure_waveforms() -> None:
    t = np.array([0.0, 1 / 160, 1 / 80, 1 / 40])
    sine = simulate_reference({"waveform": 2}, t)["pS"]            # eq. 30
    p_A = DEFAULTS["p_A"]
    np.testing.assert_allclose(sine, [p_A, (P_SUPPLY + p_A) / 2, P_SUPPLY, p_A],
                               rtol=0, atol=1e-6)
    direct = simulate_reference({"waveform": 3}, t)["pS"]
    assert np.all(direct == P_SUPPLY)


@pytest.mark.slow
def test_restart_independent_of_t0_and_grid() -> None:
    prm = {"model": 1, "waveform": 1, "duty": 0.4}
    t = np.linspace(0.0, 0.1, 101)
    a = simulate_reference(prm, t)
    b = simulate_reference(prm, t + 0.37)          # all events counted from t0
    assert np.max(np.abs(a["p2"] - b["p2"])) < 1e-3
    c = simulate_reference(prm, t[::10])           # the pieces, not the grid, stop it
    assert np.max(np.abs(c["p2"] - a["p2"][::10])) < 1e-6


def test_duty1_square_equals_direct() -> None:
    t = np.linspace(0.0, 0.05, 51)
    sq = simulate_reference({"waveform": 1, "duty": 1.0}, t)
    di = simulate_reference({"waveform": 3}, t)
    assert np.max(np.abs(sq["p2"] - di["p2"])) < 1e-9


def test_rejects_unknown_name() -> None:
    with pytest.raises(ValueError, match="p_suply"):
        simulate_reference({"p_suply": 4e5}, T_HALF)
    with pytest.raises(ValueError, match="waveform"):
        simulate_reference({"waveform": 4}, T_HALF)
