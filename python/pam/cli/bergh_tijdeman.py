"""`pam bergh-tijdeman`: the C core's small-signal response of a tube ending in a volume
against Bergh and Tijdeman's (1965) analytic one, for any geometry, optionally checked
in the time domain through pam.fmu."""

from __future__ import annotations

import argparse
import math

import numpy as np

from pam.acoustics import bergh_tijdeman as bt
from pam.acoustics import small_signal as ss
from pam.acoustics import tube_response as tr
from pam.cli import common
from pam.engine import ENGINES, params
from pam.studies import write_columns

DESCRIPTION = (
    "The tube is the pipeline (--set L, D_L, N_L; default N_L = 64), the volume the lumped "
    "bladder of Model 2 (--volume or --volume-ratio; default the FMU's bladder volume), "
    "both orifices transparent, the gas at rest at p_init; friction and capacitance are "
    "3 unless --set says otherwise. The response is p2/p12 (the volume's pressure over "
    "the tube's inlet node), from the core's analytic Jacobian, against Bergh and "
    "Tijdeman's exact laminar tube ending in a heat-conducting volume (--reference "
    "exact) or with the model's own quasi-steady physics (--reference model). --check "
    "runs the FMU (or --engine cffi) under a sine of +-delta about p_init at the given "
    "frequencies and measures the same ratio at the fundamental. Writes "
    "bergh_tijdeman.csv, bergh_tijdeman_peaks.csv, bergh_tijdeman.png (and "
    "bergh_tijdeman_check.csv with --check).")


def frequencies(text: str) -> list[float]:
    """'60,120.5' -> [60.0, 120.5]: positive frequencies, Hz."""
    out = []
    for part in (p.strip() for p in text.split(",")):
        try:
            value = float(part)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{part!r} in {text!r} is not a number") from None
        if not (math.isfinite(value) and value > 0):
            raise argparse.ArgumentTypeError(f"{part!r} in {text!r} is not a positive "
                                             "frequency")
        out.append(value)
    return out


def configure(p: argparse.ArgumentParser) -> None:
    common.add_io(p)
    volume = p.add_mutually_exclusive_group()
    volume.add_argument("--volume", type=common.positive, metavar="M3",
                        help="the end volume, m^3 (default: the FMU's bladder, "
                        "pi D0^2 L0/4)")
    volume.add_argument("--volume-ratio", type=common.positive, metavar="RATIO",
                        help="the end volume over the tube's, Vv/Vt")
    p.add_argument("--from", dest="start", type=common.positive, metavar="HZ",
                   help="lowest frequency (default: 1/points of the highest)")
    p.add_argument("--to", dest="stop", type=common.positive, metavar="HZ",
                   help=f"highest frequency (default {tr.MARGIN:g} times the third "
                   "inviscid adiabatic resonance)")
    p.add_argument("--points", type=common.count, default=600,
                   help="frequencies, evenly spaced (default 600)")
    p.add_argument("--reference", choices=("exact", "model"), default="exact",
                   help="exact laminar physics (default), or the model's own "
                   "quasi-steady physics (friction 1, 2 and capacitance 1, 2 only)")
    p.add_argument("--check", type=frequencies, default=[], metavar="HZ,HZ,...",
                   help="frequencies to check in the time domain")
    p.add_argument("--delta", type=common.positive, metavar="PA",
                   help="amplitude of the sine of --check (default 0.2 %% of p_init)")
    p.add_argument("--engine", choices=ENGINES, default="fmu",
                   help="what runs --check: fmu (pam.fmu via fmpy, default) or cffi")


def _values(args: argparse.Namespace) -> tuple[tr.Geometry, dict[str, float]]:
    sets = common.values(args)
    for name in tr.FIXED:
        if name in sets:
            raise common.UsageError(f"--set {name}: fixed by this command (the volume is "
                                    "--volume or --volume-ratio; the orifices are open)")
    v = params.full(sets)
    n_l = sets.get("N_L", 64.0)
    if n_l < 2:
        raise common.UsageError(f"--set N_L={n_l:g}: the small-signal response needs a "
                                "segmented line, N_L >= 2")
    tube = math.pi * v["D_L"] ** 2 / 4 * v["L"]
    volume = (args.volume if args.volume is not None else
              args.volume_ratio * tube if args.volume_ratio is not None else
              math.pi * v["D0"] ** 2 / 4 * v["L0"])
    geo = tr.Geometry(v["L"], v["D_L"], volume)
    values = tr.parameters(geo, {name: value for name, value in sets.items()
                                 if name not in ("L", "D_L")})
    params.preflight(values)
    return geo, values


def _model_physics(values: dict[str, float]) -> ss.Response:
    friction, capacitance = int(values["friction"]), int(values["capacitance"])
    if friction == 3 or capacitance == 3:
        raise common.UsageError("--reference model: the model's own physics is known here "
                                "for friction 1, 2 and capacitance 1, 2 only (the kernels "
                                "of option 3 live in the core)")
    # at rest the constant-lambda friction, quadratic in v, has no slope: inviscid
    impedance = bt.quasi_steady if friction == 2 else np.ones_like
    thermal = bt.isothermal if capacitance == 1 else bt.adiabatic
    return tr.analytic(values, impedance=impedance, thermal=thermal)


def _band(args: argparse.Namespace, geo: tr.Geometry, values: dict[str, float]) -> np.ndarray:
    if args.points < 2:
        raise common.UsageError(f"--points {args.points}: give at least 2")
    default = tr.band(geo, values, args.points)
    start = default[0] if args.start is None else args.start
    stop = default[-1] if args.stop is None else args.stop
    if start >= stop:
        raise common.UsageError(f"--from {start:g} --to {stop:g}: the band is empty")
    return np.linspace(start, stop, args.points)


def _table(result: tr.Result) -> str:
    lines = ["  peak   f_ref, Hz     Wo   |H_ref|   f_core, Hz   amplitude error   "
             "frequency error"]
    for i, p in enumerate(result.peaks, 1):
        core = ("no peak" if p.model is None else
                f"{p.model.freq:10.3f}   {100 * p.amplitude:+14.3f} %   "
                f"{100 * p.frequency:+13.3f} %")
        lines.append(f"  {i:4d}   {p.reference.freq:9.3f}   {p.wo:5.2f}   "
                     f"{p.reference.amplitude:7.4f}   {core}")
    if not result.peaks:
        lines.append("  (the reference has no peak in the band: overdamped)")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> None:
    geo, values = _values(args)
    common.check_rtol(args)
    reference = _model_physics(values) if args.reference == "model" else tr.exact(values)
    freq = _band(args, geo, values)
    delta = 0.002 * values["p_init"] if args.delta is None else args.delta
    if args.check:
        try:
            tr.sine_parameters(values, args.check[0], delta)
        except ValueError as error:
            raise common.UsageError(f"--delta: {error}") from None
    out = common.out_dir(args.out)
    names = ["bergh_tijdeman.csv", "bergh_tijdeman_peaks.csv", "bergh_tijdeman.png"]
    with common.staged(out) as tmp:
        result = tr.compare(values, freq, reference)
        checks = [tr.sine_run(values, f, delta, engine=args.engine, rtol=args.rtol)
                  for f in args.check]
        small = ss.bladder_over_inlet(values)(np.array(args.check)) if checks else []
        write_columns(tmp / names[0], result.columns(), fmt="%.17g")
        write_columns(tmp / names[1], _peak_columns(result), fmt="%.17g")
        if checks:
            write_columns(tmp / "bergh_tijdeman_check.csv", {
                "freq_Hz": args.check, "time_abs": [abs(c.ratio) for c in checks],
                "time_phase_deg": [np.degrees(np.angle(c.ratio)) for c in checks],
                "small_signal_abs": np.abs(small),
                "small_signal_phase_deg": np.degrees(np.angle(small)),
                "periods": [c.periods for c in checks],
                "settled": [c.settled for c in checks]}, fmt="%.17g")
            names.append("bergh_tijdeman_check.csv")
        title = (f"L = {geo.length:g} m, D = {1e3 * geo.diameter:g} mm, Vv/Vt = "
                 f"{geo.ratio:.3g}, p = {values['p_init']:g} Pa, N_L = {values['N_L']:g}, "
                 f"friction {values['friction']:g}, capacitance {values['capacitance']:g}; "
                 f"reference: {args.reference}")
        tr.plot(result, tmp / names[2], title, checks)
    print(title)
    print(_table(result))
    worst = float(result.error[np.argmax(np.abs(result.error))])
    extra = (f"; {result.extra_peaks} core peak(s) with no reference peak"
             if result.extra_peaks else "")
    print(f"amplitude ratio |H|/|H_ref| - 1 over {freq[0]:.4g} to {freq[-1]:.4g} Hz: rms "
          f"{100 * result.rms:.3f} %, worst {100 * worst:+.3f} %{extra}")
    for c, h in zip(checks, small, strict=True):
        state = f"{c.periods} periods" + ("" if c.settled else ", not settled")
        print(f"time domain at {c.freq:g} Hz ({args.engine}, delta {delta:g} Pa, {state}): "
              f"|H| {abs(c.ratio):.6g} against {abs(h):.6g} small signal "
              f"({100 * (abs(c.ratio) / abs(h) - 1):+.4f} %)")
    common.done(out, names)


def _peak_columns(result: tr.Result) -> dict[str, list[float]]:
    def core(p: tr.PeakError, field: str) -> float:
        return math.nan if p.model is None else float(getattr(p.model, field))

    return {"f_ref_Hz": [p.reference.freq for p in result.peaks],
            "wo": [p.wo for p in result.peaks],
            "ref_abs": [p.reference.amplitude for p in result.peaks],
            "f_core_Hz": [core(p, "freq") for p in result.peaks],
            "core_abs": [core(p, "amplitude") for p in result.peaks],
            "amplitude_error": [p.amplitude for p in result.peaks],
            "frequency_error": [p.frequency for p in result.peaks]}
