"""What the Bergh–Tijdeman comparison's measurement and its rendering share: the
geometries, the segment counts and options compared, the time-domain checks and where
the files are."""

from __future__ import annotations

from tools import REPO

OUT = REPO / "docs" / "figures" / "bergh_tijdeman"
RESULTS = OUT / "results.json"
DOC = REPO / "docs" / "validation.md"
WRITER = "tools/docs/bergh_tijdeman"  # the block's markers name it
# name: (L m, D mm, Vv/Vt, p_m Pa); the narrow ones are overdamped (no resonance peak)
GEOMETRIES: dict[str, tuple[float, float, float, float]] = {
    "G1": (1.0, 0.3, 0.15, 1e5),
    "G2": (1.0, 0.6, 1.0, 1e5),
    "G3": (1.0, 1.0, 0.01, 1e5),
    "G4": (1.0, 1.5, 0.15, 1e5),
    "G5": (1.0, 1.5, 3.0, 1e5),
    "G6": (1.0, 3.0, 1.0, 1e5),
    "G7": (0.25, 3.0, 5.0, 1e5),
    "G8": (1.0, 6.0, 0.01, 1e5),
    "G9": (1.0, 6.0, 3.0, 1e5),
    "G10": (1.0, 10.0, 0.15, 1e5),
    "G11": (1.0, 10.0, 1.0, 1e5),
    "G12": (2.0, 10.0, 1.0, 3e5),  # the FMU's default pipeline at 3 bar
}
N_LIST = (32, 64, 128, 256)
N_USED = 128
QUASI = ((1, 1), (1, 2), (2, 1), (2, 2))  # (friction, capacitance)
# time domain, through the engine: the geometries, and where (half the first reference
# peak's frequency, then the three peaks)
CHECKS = (("G4", 64), ("G11", 64), ("G5", 64))
# delta/p_m of the spot checks: small enough that the tube's Reynolds number stays below
# 2300, where the core's friction laws turn turbulent (NONLINEAR measures where that is)
SMALL = 2e-4
NONLINEAR = (("G4", 64, (0.002, 0.01, 0.02, 0.05, 0.1)),
             ("G11", 64, (1e-4, 6e-4, 1e-3, 2e-3, 1e-2)))
ENGINE = "fmu"
