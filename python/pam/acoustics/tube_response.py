"""A tube ending in a volume, small-signal: the C core's response
(pam.acoustics.small_signal) against Bergh and Tijdeman's
(pam.acoustics.bergh_tijdeman), and the same ratio measured in the time domain through
an engine (the FMU or the cffi core) under a small sine, so that the linearisation is
tied to what the FMU computes. The study behind `pam bergh-tijdeman` and
docs/validation.md, section 10.

The system is Model 2 as pam.acoustics.small_signal.tube_case builds it: the pipeline is
the tube (L, D_L, N_L segments), the lumped bladder the volume (a cylinder as long as it
is wide), both orifices transparent, every pressure at p_init. The response is p2/p12,
the volume's pressure over the tube's inlet node: the orifice drops out.

The analytic reference is the exact laminar tube with the volume's law the core's
capacitance option names: isothermal (1), adiabatic (2), or conducting with the
bladder's radius D0/2 (3, the long cylinder the core models); `exact` always takes the
conducting volume, the physics, whatever the options.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from scipy import optimize

from pam.acoustics import bergh_tijdeman as bt
from pam.acoustics import small_signal as ss
from pam.engine import stepper

Response = ss.Response
LAW = {1: "isothermal", 2: "adiabatic", 3: "conducting"}
# tube_case sets these; a caller may not (the geometry and the transparent orifices)
FIXED = ("model", "waveform", "N_0", "L0", "D0", "d", "zeta", "d1", "zeta1", "p_supply",
         "orifice_S", "orifice_1")
MARGIN = 1.1  # the band runs to this factor times the third lossless resonance
MATCH = 0.2  # a model peak matches a reference peak within this relative distance


@dataclass(frozen=True)
class Geometry:
    length: float  # m, the tube (L)
    diameter: float  # m, the tube (D_L)
    volume: float  # m^3, the end volume (the lumped bladder's V0)

    @property
    def radius(self) -> float:
        return 0.5 * self.diameter

    @property
    def tube_volume(self) -> float:
        return np.pi * self.radius**2 * self.length

    @property
    def ratio(self) -> float:
        """Vv/Vt."""
        return self.volume / self.tube_volume


def parameters(geo: Geometry, overrides: Mapping[str, float] | None = None) -> dict[str, float]:
    """The core's parameters: tube_case's Model 2 with N_L = 64, friction 3 and
    capacitance 3 unless `overrides` (FMU names, none of FIXED) say otherwise."""
    extra = {"N_L": 64.0, "friction": 3.0, "capacitance": 3.0} | dict(overrides or {})
    bad = sorted(set(extra) & set(FIXED))
    if bad:
        raise ValueError(f"{', '.join(bad)}: fixed by the tube-and-volume system")
    p_mean = extra.pop("p_init", ss.full_values({})["p_init"])
    return ss.tube_case(length=geo.length, diameter=geo.diameter, volume=geo.volume,
                        p_mean=p_mean, capacitance=int(extra.pop("capacitance")),
                        segments=int(extra.pop("N_L")), **extra)


def gas(values: Mapping[str, float]) -> bt.Gas:
    """The gas of a parameter set, at rest at p_init."""
    v = ss.full_values(values)
    return bt.Gas(p_mean=v["p_init"], temperature=v["T_S"], gas_constant=v["R"], k=v["k"],
                  mu=v["mu"], prandtl=v["Pr"])


def analytic(values: Mapping[str, float], law: bt.VolumeLaw | None = None,
             **physics: bt.Transfer) -> Response:
    """Bergh and Tijdeman for the system of `values`: the volume law of its capacitance
    option unless `law` is given; `physics` replaces the exact laminar functions
    (impedance, thermal, volume_thermal of bt.pressure_ratio)."""
    v = ss.full_values(values)
    law = law or LAW[int(v["capacitance"])]
    g, radius = gas(v), 0.5 * v["D_L"]
    volume = np.pi * v["D0"] ** 2 / 4 * v["L0"]

    def response(freq: np.ndarray) -> np.ndarray:
        return bt.pressure_ratio(np.asarray(freq, dtype=float), length=v["L"], radius=radius,
                                 volume=volume, gas=g, volume_law=law,
                                 volume_radius=0.5 * v["D0"], **physics)

    return response


def exact(values: Mapping[str, float]) -> Response:
    """The physics: the exact laminar tube ending in a heat-conducting volume."""
    return analytic(values, "conducting")


def lossless_resonances(geo: Geometry, sound_speed: float, count: int = 3) -> np.ndarray:
    """The inviscid adiabatic resonances (Hz): the roots x of cos x = (Vv/Vt) x sin x,
    one in each (j pi, j pi + pi/2), f = x a0/(2 pi L)."""
    def residual(x: float) -> float:
        return float(np.cos(x) - geo.ratio * x * np.sin(x))

    roots = [optimize.brentq(residual, j * np.pi, j * np.pi + 0.5 * np.pi)
             for j in range(count)]
    return np.array(roots) * sound_speed / (2.0 * np.pi * geo.length)


def band(geo: Geometry, values: Mapping[str, float], points: int = 1200) -> np.ndarray:
    """The comparison band: from 1/points of its top to MARGIN times the third lossless
    resonance, evenly spaced."""
    top = MARGIN * lossless_resonances(geo, gas(values).sound_speed)[-1]
    return np.linspace(top / points, top, points)


@dataclass(frozen=True)
class PeakError:
    reference: ss.Peak
    model: ss.Peak | None  # None: the model has no peak there
    wo: float  # shear wave number at the reference peak

    @property
    def amplitude(self) -> float:
        return np.nan if self.model is None else self.model.amplitude / self.reference.amplitude - 1

    @property
    def frequency(self) -> float:
        return np.nan if self.model is None else self.model.freq / self.reference.freq - 1


def phase(h: np.ndarray) -> np.ndarray:
    """The phase in degrees, unwrapped along the frequency axis (a lag grows past 180)."""
    return np.degrees(np.unwrap(np.angle(h)))


@dataclass(frozen=True)
class Result:
    freq: np.ndarray
    model: np.ndarray  # complex H of the core
    reference: np.ndarray  # complex H of the reference
    peaks: list[PeakError]  # the reference's lowest three, each with its match
    extra_peaks: int  # model peaks that match no reference peak

    @property
    def error(self) -> np.ndarray:
        return np.abs(self.model) / np.abs(self.reference) - 1.0

    @property
    def rms(self) -> float:
        return float(np.sqrt(np.mean(self.error**2)))

    def columns(self) -> dict[str, np.ndarray]:
        return {"freq_Hz": self.freq, "core_abs": np.abs(self.model),
                "core_phase_deg": phase(self.model), "reference_abs": np.abs(self.reference),
                "reference_phase_deg": phase(self.reference), "amplitude_error": self.error}


def compare(values: Mapping[str, float], freq: np.ndarray,
            reference: Response | None = None, model: Response | None = None) -> Result:
    """The core (or `model`) against `reference` (default: exact) over freq."""
    model = model or ss.bladder_over_inlet(values)
    reference = reference or exact(values)
    m_peaks, r_peaks = ss.peaks(model, freq), ss.peaks(reference, freq)[:3]
    v, used = ss.full_values(values), set()
    matched = []
    for r in r_peaks:
        near = [i for i, p in enumerate(m_peaks) if abs(p.freq / r.freq - 1) < MATCH]
        best = min(near, key=lambda i: abs(m_peaks[i].freq - r.freq), default=None)
        if best is not None:
            used.add(best)
        wo = float(bt.shear_wave_number(np.array([r.freq]), 0.5 * v["D_L"], gas(v))[0])
        matched.append(PeakError(r, None if best is None else m_peaks[best], wo))
    top = r_peaks[-1].freq * (1 + MATCH) if r_peaks else freq[-1]
    extra = sum(1 for i, p in enumerate(m_peaks) if i not in used and p.freq <= top)
    return Result(freq, model(freq), reference(freq), matched, extra)


# ---- the time domain -----------------------------------------------------------------------

@dataclass(frozen=True)
class SineRun:
    freq: float  # Hz
    ratio: complex  # p2/p12 at the fundamental, in the periodic regime
    change: float  # |ratio - that of the window before| / |ratio|
    periods: int  # simulated
    settled: bool
    speed: float  # largest |v| of the tube's first segment over the last window, m/s


def sine_parameters(values: Mapping[str, float], freq: float,
                    delta: float) -> dict[str, float]:
    """The sine valve pressure (eq. 30) between p_m - delta and p_m + delta: pS =
    p_m - delta cos(2 pi n t), which starts at its trough from the rest at p_m."""
    p_mean = ss.full_values(values)["p_init"]
    if not 0.0 < delta < p_mean:
        raise ValueError(f"delta {delta:g} Pa is not in (0, p_init = {p_mean:g} Pa)")
    return dict(values) | {"waveform": 2, "n": freq, "p_A": p_mean - delta,
                           "p_supply": p_mean + delta}


def fundamental(y: np.ndarray, periods: int) -> complex:
    """The complex amplitude at `periods` cycles over the samples of a whole number of
    periods, fitted by least squares together with a mean and a linear drift (a slow
    mode still decaying); the drift is fitted, not removed first, because a sine over
    whole periods is itself correlated with time."""
    x = 2.0 * np.pi * periods * np.arange(y.size) / y.size
    basis = np.column_stack([np.ones(y.size), x - x.mean(), np.cos(x), np.sin(x)])
    c = np.linalg.lstsq(basis, y, rcond=None)[0]
    return complex(c[2], -c[3])


def sine_run(values: Mapping[str, float], freq: float, delta: float, *,
             engine: str = "fmu", rtol: float = 1e-8, samples: int = 64,
             tolerance: float = 1e-4, cap: float = 3.0) -> SineRun:
    """p2/p12 at the fundamental under a sine of amplitude delta at freq (Hz), run by
    `engine` from rest period by period in windows of W periods (at least 4 and 0.05 s)
    until two successive windows agree within `tolerance`, or `cap` s simulated."""
    window = max(4, int(np.ceil(0.05 * freq)))
    run = stepper(engine, sine_parameters(values, freq, delta), rtol)
    phase = np.arange(window * samples) / (window * samples)
    previous, periods = None, 0
    try:
        while True:
            t = (periods + window * (phase + 1.0 / (window * samples))) / freq
            out = run.advance(t, ("p12", "p2", "v"))
            periods += window
            ratio = fundamental(out["p2"], window) / fundamental(out["p12"], window)
            change = np.inf if previous is None else abs(ratio - previous) / abs(ratio)
            if change <= tolerance or periods / freq >= cap:
                return SineRun(freq, ratio, float(change), periods, change <= tolerance,
                               float(np.abs(out["v"]).max()))
            previous = ratio
    finally:
        run.close()



# ---- the figure --------------------------------------------------------------------------

def plot(result: Result, path: Path, title: str = "",
         checks: Sequence[SineRun] = ()) -> None:
    """|p2/p12| and its phase, the core's against the reference's, the time-domain
    checks as crosses, and the core's amplitude error below."""
    fig = Figure(figsize=(8, 7.5))
    FigureCanvasAgg(fig)
    top, middle, bottom = fig.subplots(3, 1, sharex=True,
                                       gridspec_kw={"height_ratios": [2, 1, 1]})
    f = result.freq
    top.semilogy(f, np.abs(result.reference), "k-", lw=1.2, label="Bergh and Tijdeman")
    top.semilogy(f, np.abs(result.model), "C0--", lw=1.2, label="C core, small signal")
    middle.plot(f, phase(result.reference), "k-", lw=1.2)
    middle.plot(f, phase(result.model), "C0--", lw=1.2)
    if checks:
        freqs = [c.freq for c in checks]
        top.semilogy(freqs, [abs(c.ratio) for c in checks], "x", color="C3", ms=8,
                     label="time domain")
        # on the unwrapped branch of the reference at the same frequency
        wrapped = np.interp(freqs, f, phase(result.reference))
        angles = np.degrees([np.angle(c.ratio) for c in checks])
        middle.plot(freqs, angles + 360 * np.round((wrapped - angles) / 360), "x",
                    color="C3", ms=8)
    for p in result.peaks:
        top.axvline(p.reference.freq, color="grey", lw=0.6, ls=":")
    bottom.plot(f, 100 * result.error, "C0-", lw=1)
    bottom.axhline(0, color="grey", lw=0.5)
    top.set_ylabel("|p2/p12|")
    middle.set_ylabel("phase, deg")
    bottom.set_ylabel("|H|/|H_ref| - 1, %")
    bottom.set_xlabel("frequency, Hz")
    top.legend(fontsize=8)
    top.set_title(title, fontsize=9)
    for ax in (top, middle, bottom):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120, format="png")
