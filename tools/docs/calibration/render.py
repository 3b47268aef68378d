"""docs/calibration.md and its two figures from docs/figures/calibration/ alone (every
number on the page comes from those files); the prose is in templates/.

    .venv/bin/python -m tools.docs.calibration --render-only
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from pam.calibration import COLLINEAR, NOISE, OFFSET, RTOL
from pam.criteria import bands
from pam.engine import params
from tools.docs.calibration.settings import (
    COARSE,
    DOC,
    DUTY,
    EXAMPLE,
    EXAMPLE_DUTY,
    EXAMPLE_TRUTH,
    FREQUENCIES,
    OUT,
    RESULTS,
    SAMPLES,
    SHORT,
    TRAIN,
    TRUTH,
    TRUTH_ORIFICES,
)
from tools.docs.figures import canvas
from tools.docs.templating import environment

TEMPLATES = environment(__file__)
LAST = 0.5  # s: the held-out traces' amplitude is the peak to peak of their last 0.5 s
MODELS = ("truth", *[k for name in COARSE for k in (name, f"{name}-datasheet")])


def read(path: Path) -> dict[str, np.ndarray]:
    table = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8",
                          deletechars="")
    return {name: np.asarray(table[name]) for name in table.dtype.names}


def _band_text(values: np.ndarray, mask: np.ndarray) -> str:
    return ", ".join(f"{lo:.4g}" if lo == hi else f"{lo:.4g}-{hi:.4g}"
                     for lo, hi in bands(values, mask)) or "none"


def _fit(folder: str) -> dict:
    """A fit of the example, with each estimate's error against the rig's truth in
    standard errors."""
    fit = json.loads((OUT / EXAMPLE / folder / "fit.json").read_text())
    truth = {**EXAMPLE_TRUTH, "p2.offset": OFFSET["p2"]}
    fit["z"] = {name: (fit["estimates"][name] - value) / fit["stderr"][name]
                for name, value in truth.items() if fit["stderr"].get(name)}
    fit["truth"] = truth
    return fit


def _scan(folder: str) -> dict:
    scan = read(OUT / EXAMPLE / folder / "scan.csv")
    p = scan["p_undesirable"]
    return {"sure": int((p >= 0.95).sum()), "never": int((p <= 0.05).sum()),
            "uncertain": [f"{v:.4g}" for v in scan["n"][(p > 0.05) & (p < 0.95)]],
            "points": int(p.size)}


def example(results: dict) -> dict:
    """The commands as the page prints them and their output, by name; the fits' errors
    against the rig's truth; what the scans say."""
    runs = {e["name"]: {"command": "pam " + " ".join(e["args"]),
                        "printed": e["printed"].rstrip(), "wall_s": e["wall_s"]}
            for e in results["example"]}
    return {"runs": runs, "fit": _fit("fit"), "short_fit": _fit("short-fit"),
            "confounded": _fit("confounded"), "scan": _scan("scan"),
            "short_scan": _scan("short-scan")}


def model_form(results: dict) -> dict:
    fits = {name: json.loads((OUT / f"fit_{name}.json").read_text()) for name in COARSE}
    predicted = read(OUT / "predictions.csv")
    t = predicted["time"]
    last = t >= t[-1] - LAST
    errors = {}
    for name in COARSE:
        rows = []
        for n in FREQUENCIES:
            truth, model = predicted[f"truth_{n:g}Hz"], predicted[f"{name}_{n:g}Hz"]
            amplitude = float(np.ptp(truth[last]))
            rows.append({"n": n, "rms_kPa": 1e-3 * float(np.sqrt(np.mean((model - truth) ** 2))),
                         "amplitude_kPa": 1e-3 * amplitude,
                         "amplitude_error_percent":
                             100 * (float(np.ptp(model[last])) / amplitude - 1)})
        errors[name] = rows
    scans = {key: read(OUT / f"scan_{key}.csv") for key in MODELS}
    truth_bad = scans["truth"]["undesirable"].astype(bool)
    values = scans["truth"]["n"]
    verdicts = {key: {"bands": _band_text(values, s["undesirable"].astype(bool)),
                      "undesirable": int(s["undesirable"].sum()),
                      "agree": int((s["undesirable"].astype(bool) == truth_bad).sum()),
                      "long": int(sum((s["regime1"] != "periodic") | (s["regime2"] != "periodic")))}
                for key, s in scans.items()}
    return {"fits": fits, "errors": errors, "verdicts": verdicts, "points": int(values.size),
            "truth": TRUTH, "train": TRAIN, "coarse": COARSE, "seconds": {
                key: results.get(f"scan_{key}_s") for key in MODELS}}


def page(results: dict) -> str:
    return TEMPLATES.get_template("page.md.j2").render(
        results=results, example=example(results), study=model_form(results),
        example_dir=f"figures/calibration/{EXAMPLE}", defaults=params.defaults(),
        noise=NOISE, offset=OFFSET, collinear=COLLINEAR, rtol=RTOL, samples=SAMPLES,
        example_duty=EXAMPLE_DUTY, short=SHORT, orifices=TRUTH_ORIFICES,
        duty=[value for _, value in DUTY], last=LAST)


def draw(into: Path) -> list[Path]:
    """The held-out traces against the truth, and the verdicts of every scan."""
    predicted = read(OUT / "predictions.csv")
    t = predicted["time"]
    fig = canvas(9, 2.6 * len(FREQUENCIES))
    axes = fig.subplots(len(FREQUENCIES), 1)
    window = t >= t[-1] - 0.2
    for ax, n in zip(axes, FREQUENCIES, strict=True):
        ax.plot(t[window], 1e-3 * predicted[f"truth_{n:g}Hz"][window], color="k", lw=1.2,
                label="truth (N = 64, every option)")
        for k, name in enumerate(COARSE):
            ax.plot(t[window], 1e-3 * predicted[f"{name}_{n:g}Hz"][window], lw=1,
                    color=f"C{k}", label=f"{name}, fitted at {TRAIN:g} Hz")
        ax.set_ylabel("p2, kPa")
        ax.set_title(f"{n:g} Hz" + (" (the training trace)" if n == TRAIN else " (held out)"),
                     fontsize=9, loc="left")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time, s (the last 0.2 s of each trace)")
    fig.tight_layout()
    first = into / "model_form.png"
    fig.savefig(first, dpi=100)
    fig = canvas(9, 3.2)
    ax = fig.subplots()
    for row, key in enumerate(MODELS):
        scan = read(OUT / f"scan_{key}.csv")
        bad = scan["undesirable"].astype(bool)
        ax.scatter(scan["n"][bad], np.full(bad.sum(), row), marker="|", s=120, color="C3")
    ax.set_yticks(range(len(MODELS)), MODELS)
    ax.invert_yaxis()
    ax.set_xlabel("n, Hz: undesirable frequencies (|divergence| > 50 %)")
    ax.grid(alpha=0.3, axis="x")
    fig.tight_layout()
    second = into / "model_form_bands.png"
    fig.savefig(second, dpi=100)
    return [first, second]


def documents() -> dict[Path, str]:
    return {DOC: page(json.loads(RESULTS.read_text()))}


def write() -> None:
    for path, text in documents().items():
        path.write_text(text)
    draw(OUT)
    print("wrote docs/calibration.md and its figures")
