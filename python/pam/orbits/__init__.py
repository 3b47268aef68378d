"""Periodic orbits of any period map z -> Phi_T(z), with no model: Newton shooting,
Newton-Krylov and Anderson (shooting, on the Krylov tools of krylov), the Floquet
multipliers, why an orbit is flagged (note_of), and one BLAS thread while an orbit is
solved for (blas). pam's own period map (pam.regime) and the closed loop's
(pam.loop) both solve with it.

May import no other pam subpackage.
"""

from pam.orbits.blas import one_thread
from pam.orbits.shooting import Memory, Options, Orbit, PeriodMap, note_of, response

__all__ = ["Memory", "Options", "Orbit", "PeriodMap", "note_of", "one_thread", "response"]
