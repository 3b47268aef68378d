"""Small-signal acoustics of the lines: the exact functions of laminar gas in a rigid
tube and the sums of exponentials that stand for its memory (laminar_tube), Bergh and
Tijdeman's analytic response of a tube ending in a volume (bergh_tijdeman), the
lossless lines' wave speeds and modes (line_modes), the C core's frequency response
from its analytic Jacobian (small_signal), and the study that sets the core against
Bergh and Tijdeman, in the frequency and the time domain (tube_response: `pam
bergh-tijdeman`, docs/validation.md, section 10).

May import pam.engine. Its interface is its five modules, each used as a namespace
(bt.pressure_ratio, ss.linearise, tr.compare).
"""

from pam.acoustics import bergh_tijdeman, laminar_tube, line_modes, small_signal, tube_response

__all__ = ["bergh_tijdeman", "laminar_tube", "line_modes", "small_signal", "tube_response"]
