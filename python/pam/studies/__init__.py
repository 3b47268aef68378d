"""The studies of the open system and their outputs: the paper's steps 1-4 over a range
(scans: scans of one parameter, maps over two), one comparison of A with B with its
traces (compare: `pam compare`), the paper's figures 4-7 and their table
(paper_figures: `pam reproduce`), the segmented lines against analytic acoustics and
their convergence in N (validation), the waves along the lines (profile), the figures
(plots), CSV tables (tables) and the setup script's plot of an `fmpy simulate` result
(csvplot, run as `python -m pam.studies.csvplot`; not imported here, since it sets
pyplot's backend).

May import pam.criteria, pam.model, pam.engine, pam.regime and pam.acoustics. The
modules validation, profile and plots are public as namespaces; the rest through the
names below.
"""

from pam.studies import plots, profile, validation
from pam.studies.compare import compare_traced, summary_columns, trace_columns
from pam.studies.paper_figures import case_pairs, reproduce
from pam.studies.scans import (
    PAPER_SIDES,
    MapResult,
    Pair,
    ScanResult,
    Sides,
    compare_many,
    comparison_columns,
    divergence_map,
    map_pairs,
    model_pair,
    preflight_pairs,
    scan,
    scan_pairs,
)
from pam.studies.tables import write_columns

__all__ = ["PAPER_SIDES", "MapResult", "Pair", "ScanResult", "Sides", "case_pairs",
           "compare_many", "compare_traced", "comparison_columns", "divergence_map",
           "map_pairs", "model_pair", "plots", "preflight_pairs", "profile", "reproduce",
           "scan", "scan_pairs", "summary_columns", "trace_columns", "validation",
           "write_columns"]
