"""The paper's cases (docs/model.md, section 11) as parameter overrides of the defaults.

All of the paper's figures use the sine valve pressure (eq. 30) and p_supply 0.5 MPa
(the default). zeta1 = zeta2 in the paper's Section 3 is read as zeta = zeta1
(docs/model.md, section 12, reading 7).
"""

from __future__ import annotations

_SINE = {"waveform": 2}
_FIG6 = {**_SINE, "n": 15, "D0": 0.04, "L0": 1.0, "L": 1.0, "D_L": 0.02,
         "zeta": 18.0, "zeta1": 18.0, "d": 0.016, "d1": 0.016}

PAPER_CASES: dict[str, dict[str, float]] = {
    "fig4a": {**_SINE, "L0": 1.0},
    "fig4b": {**_SINE},
    "fig5a": {**_SINE, "L": 0.5},
    "fig5b": {**_SINE, "L": 2.0},
    "fig6a": {**_FIG6},
    "fig6b": {**_FIG6, "n": 40},
    "fig7": {**_SINE, "L": 1.0},
}

# Divergence (A1 - A2)/A2 in percent as the paper states it (fig7: of the force).
PAPER_DIVERGENCE: dict[str, float] = {"fig4b": 240.0, "fig5a": 360.0, "fig6b": 500.0,
                                      "fig7": 300.0}
