"""What each physics option costs at N = 32: the ODE states it adds and the CPU time per
simulated second, side by side with the paper's laws on the same segmented lines."""

from __future__ import annotations

from bench.core_runs import grid
from bench.report import md_table
from bench.timing import side_by_side
from pam.engine import core

N, T = 32, 0.5
ISO = {"orifice_S": 2, "orifice_1": 2, "b_S": 0.3, "b_1": 0.3}
SWITCHING = {"t_open": 2e-3, "t_close": 2e-3}
OPTIONS: list[tuple[str, dict]] = [
    ("the paper's laws (friction 1, capacitance 1, orifice 1)", {}),
    ("friction 2 (Reynolds)", {"friction": 2}),
    ("friction 3 (unsteady wall shear)", {"friction": 3}),
    ("capacitance 2 (adiabatic)", {"capacitance": 2}),
    ("capacitance 3 (wall heat)", {"capacitance": 3}),
    ("friction 3 + capacitance 3", {"friction": 3, "capacitance": 3}),
    ("ISO 6358 orifices, b = 0.3", ISO),
    ("valve switching, 2 ms", SWITCHING),
    ("all of the above", {"friction": 3, "capacitance": 3} | ISO | SWITCHING),
]


def option_costs(reps: int) -> str:
    """Model 1 (N_L = N_0 = 32) and Model 2 (N_L = 32), square PWM at the Fig. 4b
    defaults, 0.5 s, 1 ms outputs, the FMU's default solver (BDF, rtol 1e-6). Each
    repetition runs every configuration once, so load falls on all alike."""
    configs = {(model, name): {"model": model, "N_L": N, "N_0": N if model == 1 else 1}
               | extra for model in (1, 2) for name, extra in OPTIONS}
    t = grid(T)
    runs = side_by_side({key: lambda p=params: core.simulate(p, t)
                         for key, params in configs.items()}, reps)
    rows = []
    for model in (1, 2):
        base_key = (model, OPTIONS[0][0])
        base_states = core.state_count(configs[base_key])
        base_cpu = runs[base_key].cpu_median
        for name, _ in OPTIONS:
            key = (model, name)
            states = core.state_count(configs[key])
            per_s = runs[key].cpu_median / T
            rows.append([f"Model {model}", name, states, states - base_states,
                         f"{per_s:.3g}", f"{1 / per_s:.3g}",
                         f"{runs[key].cpu_median / base_cpu:.2f}",
                         f"{runs[key].last[1].steps / T:.0f}"])
    return md_table(["model", "options", "states", "states added", "CPU s per simulated s",
                     "x real time (CPU)", "against the paper's laws", "steps per simulated s"],
                    rows) + (f"\n\nMedians of {reps} runs of {T:g} s each, CPU time of this "
                             "process (the machine is shared: CPU time, not wall).")
