"""Plot the model's steady swimming speed against tail-beat frequency.

Reads the CSV files written by the `speed_curve` example (columns
`tbf,speed`, TBF in Hz, speed in m/s averaged over whole cycles after a
40 s settling run) and writes docs/speed_curve.png. Regenerate the data
from the repository root with

    cargo run --release --example speed_curve -- 6.0       > docs/data/speed_6v0.csv
    cargo run --release --example speed_curve -- 7.4       > docs/data/speed_7v4.csv
    cargo run --release --example speed_curve -- 6.0 ideal > docs/data/speed_ideal.csv

and then run this script with any Python that has numpy and matplotlib:

    python docs/scripts/plot_speed_curve.py

The only number taken from the seed paper is the peak it reports in its
text (17.3 cm/s near 1.1 Hz); the paper's Fig. 5a itself is not reproduced.
The shaded box is the acceptance window of the calibration: peak speed
within 30 % of 17.3 cm/s and peak TBF between 0.7 and 1.5 Hz.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DOCS = Path(__file__).resolve().parent.parent
DATA = DOCS / "data"
BODY_LENGTH = 0.74  # m, the paper's robot
PAPER_PEAK = (1.1, 17.3)  # (Hz, cm/s), seed paper, Sec. 3 text


def load(name):
    d = np.genfromtxt(DATA / name, delimiter=",", names=True)
    return d["tbf"], d["speed"]


def main():
    curves = [
        ("speed_6v0.csv", "servos, 6.0 V", "C0", "-o", (12, -26)),
        ("speed_7v4.csv", "servos, 7.4 V", "C3", "-s", (8, 6)),
        ("speed_ideal.csv", "ideal servos (prescribed joints)", "0.4", "--", None),
    ]
    fig, (ax, bx) = plt.subplots(
        1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [3, 2]}
    )
    lo, hi = 0.7 * PAPER_PEAK[1], 1.3 * PAPER_PEAK[1]
    ax.fill_between([0.7, 1.5], lo, hi, color="0.9", zorder=0,
                    label="calibration window (issue)")
    for name, label, color, style, offset in curves:
        f, u = load(name)
        ax.plot(f, 100 * u, style, color=color, ms=3.5, label=label)
        bx.plot(f, u / f / BODY_LENGTH, style, color=color, ms=3.5, label=label)
        if offset is not None:
            k = int(np.argmax(u))
            ax.annotate(f"{100 * u[k]:.1f} cm/s\nat {f[k]:.1f} Hz",
                        (f[k], 100 * u[k]), textcoords="offset points",
                        xytext=offset, fontsize=8, color=color)
    ax.plot(*PAPER_PEAK, "k*", ms=11, label="paper: reported peak 17.3 cm/s, 1.1 Hz")
    ax.set_xlabel("tail-beat frequency f [Hz]")
    ax.set_ylabel("steady forward speed U [cm/s]")
    ax.set_xlim(0, 2.9)
    ax.set_ylim(0, 42)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title("Speed vs TBF (wavelength 0.74 m, fin span 0.05 m)", fontsize=10)
    # Below about 0.8 Hz the example's 40 s settling run is too short for the
    # quadratic-drag approach to the final speed (time scale m / (k U), about
    # 45 s at 0.3 Hz), so the speeds there are still rising (docs/MODEL.md,
    # Sec. 13).
    bx.axvspan(0.0, 0.75, color="0.92", zorder=0)
    bx.text(0.05, 0.01, "not yet steady\nafter 40 s", fontsize=7, color="0.35")
    bx.set_xlabel("tail-beat frequency f [Hz]")
    bx.set_ylabel("stride length U / (f L) [body lengths]")
    bx.set_xlim(0, 2.9)
    bx.set_ylim(0, 0.3)
    bx.grid(alpha=0.3)
    bx.set_title("Stride length per tail beat", fontsize=10)
    fig.tight_layout()
    out = DOCS / "speed_curve.png"
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
