"""Harness for pam.fmu, the Pipeline-PAM model of Kotkas, Donskoy et al. (2024).

The package map: a subpackage per job, in this order; a module imports its own
subpackage's modules freely and the subpackages above it in this list only, through
their public interface (`from pam.engine import core`, each name in the subpackage's
`__all__`), never their modules (a test checks this; each subpackage's docstring says
what it holds):

1. criteria: when a run counts as periodic, its amplitude, the divergence and the
   undesirable bands of docs/model.md, section 10 (no model)
2. orbits: periodic orbits of any period map: shooting, Floquet multipliers (no model)
3. model: the independent scipy reference solution and the model's formulas, the
   paper's cases
4. engine: running the C core: the native files, the core library through cffi,
   pam.fmu through fmpy, parameters by FMU name, the engines that advance one run, the
   workers that runs go to
5. regime: the periodic regime of one configuration (simulated, or by shooting), and
   the long runs it is checked against
6. acoustics: small-signal acoustics: laminar tubes, Bergh and Tijdeman, the lines'
   modes, the core's frequency response, and the core against Bergh and Tijdeman
7. studies: scans and maps, comparisons, the paper's figures, the validation of the
   segmented lines, the waves along them, figures and tables
8. loop: the closed loop of valve, muscle, load and controller: its description, its
   co-simulation and in-process runs, its reference, its periodic orbit, its scan
9. calibration: the parameters of a rig estimated from its measured traces (bounded
   least squares through the core), their uncertainty, and that uncertainty carried
   through the scans
10. cli: the `pam` command, a module per subcommand, each imported only when it runs

The native files (the FMUs, the core library and its header) are in _native/, or where
$PAM_FMU, $PAM_FMU3, $PAM_MUSCLE_FMU, $PAM_CONTROLLER_FMU and $PAM_CORE_LIB say.
"""

__version__ = "0.2.0"
