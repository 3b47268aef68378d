"""Harness for pam.fmu, the Pipeline-PAM model of Kotkas, Donskoy et al. (2024).

The modules in layers; each imports pam modules of the layers above it only (a test
checks this; a new module belongs in a layer here):

1. reference (the independent scipy solver, and every formula of the model the harness
   needs: areas, volumes, masses, front delays), line_modes (wave speeds and the
   lossless lines' modes), analysis (the
   periodic rule, amplitudes, divergence, bands; no model), cases (the paper's),
   tables (CSV), executor (inline, local processes or Dask), paths (the native files in
   _native/, or $PAM_FMU, $PAM_CORE_LIB), csvplot, tube_acoustics (the exact laminar
   tube functions), muscle (the closed loop's muscle, load and controller physics)
2. core (the C core through cffi), fmu (pam.fmu through fmpy), bergh_tijdeman (the
   analytic response of a tube ending in a volume), loop_reference (the closed loop as
   one scipy hybrid system: reference and muscle composed), loop_metrics (settling,
   steady error, vibration; no model), loop_system (the loop described once; its SSD)
3. params (parameters by FMU name, checked against the core's table), small_signal (the
   core's frequency response from its Jacobian), loop_core (the closed loop's three
   units stepped in process through the core library)
4. steppers (the cffi and fmu engines advancing one run through a grid of times),
   loop_runners (the loop's SSP through fmpy's SSP support, libcosim, one container
   FMU, or loop_core)
5. regime (the periodic regime of one configuration: Settings, REGIMES, find)
6. scan, compare, validation, profile, plots, tube_response (the studies and their
   figures; tube_response: the core against Bergh and Tijdeman), loop_plots (the
   closed loop's figures)
7. reproduce (the paper's figures 4-7), loop (a closed-loop run)
8. loop_periodic (the closed loop's positioning point as a periodic orbit, by shooting)
9. loop_scan (the closed loop's frequency scan beside the paper's algorithm, simulated
   or periodic)
10. cli (the `pam` command: a module per subcommand on cli.common, none importing
    another)
"""

__version__ = "0.2.0"
