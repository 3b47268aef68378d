"""The model outside C: the independent scipy reference solution of docs/model.md and
every formula of the model the harness needs (reference: areas, volumes, masses, front
delays, node geometry), and the paper's cases as overrides of the defaults (cases).

May import no other pam subpackage: it is written from docs/model.md alone, to check
the C core against.
"""

from pam.model import reference
from pam.model.cases import PAPER_CASES, PAPER_DIVERGENCE
from pam.model.reference import full_params, simulate_reference

__all__ = ["PAPER_CASES", "PAPER_DIVERGENCE", "full_params", "reference",
           "simulate_reference"]
