"""Plots a result CSV written by `fmpy simulate` (one panel per variable), for the
setup script's main job: python -m pam.studies.csvplot RESULT.csv PLOT.png"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from fmpy.util import read_csv  # noqa: E402

UNITS = {"pS": "Pa", "p2": "Pa", "F2": "N"}


def plot_csv(csv: Path, png: Path) -> None:
    result = read_csv(str(csv))
    names = [n for n in result.dtype.names if n != "time"]
    fig, axes = plt.subplots(len(names), 1, sharex=True, figsize=(8, 2.2 * len(names)),
                             squeeze=False)
    for ax, name in zip(axes[:, 0], names, strict=True):
        ax.plot(result["time"], result[name], lw=1)
        ax.set_ylabel(f"{name} [{UNITS.get(name, '')}]")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(csv.name)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    plot_csv(Path(sys.argv[1]), Path(sys.argv[2]))
