"""Candidate mechanisms for the paper's speed peak near 1 Hz, run through
fish.fmu: the steady-speed curve at wavelength 0.74 m and 6 V for each
variant of the defaults; prints the peak, the speed at the paper's 1.1 Hz
and the fall above the peak, and writes docs/data/mechanisms.csv.

Each run is measured as the sweep measures it (sweep.Settings with the
adaptive integrator at 1e-6: speeds settled to 0.2 %, at most 240 s), so
the defaults row is the sweep's 0.74 m, 6 V curve (docs/data/
sweep_defaults.csv) point for point, and a figure quoted for the defaults
is the same from either.

    .venv/bin/python docs/scripts/mechanism_study.py [--fmu target/fmu/fish.fmu]
        [--only NAME_PREFIX ...]

--only runs the variants whose names start with one of the prefixes and
replaces their rows in the existing CSV, keeping the others.
"""

import argparse
import csv
import math
from pathlib import Path

import numpy as np

from fishtools import sweep

VARIANTS = [
    ("defaults", {}),
    ("J_r = 0 (lower bound)", {"servo_rotor_inertia": 0.0}),
    ("J_r = 0.0036 (transit bound)", {"servo_rotor_inertia": 0.0036}),
    ("Kp = 150 V/rad (transit bound)", {"servo_kp": 150.0}),
    ("Kp = 1000 V/rad", {"servo_kp": 1000.0}),
    ("Kd = 0", {"servo_kd": 0.0}),
    ("Kd = 3 V s/rad", {"servo_kd": 3.0}),
    ("fin_span = 0.10 m", {"fin_span": 0.10}),
    ("fin_span = 0.12 m", {"fin_span": 0.12}),
    ("fin_span = 0.10 m, J_r = 0.0036", {"fin_span": 0.10, "servo_rotor_inertia": 0.0036}),
    ("tail_drag_coefficient = 2", {"tail_drag_coefficient": 2.0}),
    ("drag_coefficient = 0.4", {"drag_coefficient": 0.4}),
    ("added_mass_coefficient = 0.5", {"added_mass_coefficient": 0.5}),
    ("amplitude_scale = 1.5", {"amplitude_scale": 1.5}),
    ("amplitude_scale = 2.0", {"amplitude_scale": 2.0}),
    ("old servo (Kp 40, J_r 0.02; contradicts the data sheet)",
     {"servo_kp": 40.0, "servo_rotor_inertia": 0.02}),
    # The hobby servo's own command path: the 50 Hz pulse frame (command
    # sampled and held every T_u) and the position loop's deadband.
    ("command update T_u = 20 ms (50 Hz)", {"servo_command_period": 0.02}),
    ("command update T_u = 10 ms (100 Hz)", {"servo_command_period": 0.01}),
    ("deadband 0.2 deg", {"servo_deadband": math.radians(0.2)}),
    ("deadband 0.5 deg", {"servo_deadband": math.radians(0.5)}),
    ("deadband 1 deg", {"servo_deadband": math.radians(1.0)}),
    ("T_u = 20 ms and deadband 0.5 deg",
     {"servo_command_period": 0.02, "servo_deadband": math.radians(0.5)}),
]

TBF = [round(0.1 * k, 1) for k in range(3, 29)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fmu")
    ap.add_argument("--out", default="docs/data/mechanisms.csv")
    ap.add_argument("--only", nargs="+", metavar="NAME_PREFIX")
    args = ap.parse_args()
    variants = [(n, v) for n, v in VARIANTS
                if not args.only or any(n.startswith(p) for p in args.only)]
    # As `python -m fishtools.sweep --integrator dopri5` (rtol 1e-6) measures.
    settings = sweep.Settings(integrator_tolerance=1e-6)
    points = [p for _, v in variants for p in sweep.grid(TBF, [0.74], [6.0], v)]
    rows = sweep.sweep(points, args.fmu, settings)
    out = []
    print(f"{'variant':58s} peak [cm/s] at [Hz]  U(1.1 Hz)  U(2.8)/peak  St(peak)")
    for k, (name, _) in enumerate(variants):
        sub = rows[k * len(TBF):(k + 1) * len(TBF)]
        u = np.array([r["speed"] for r in sub])
        i = int(np.argmax(u))
        at11 = u[TBF.index(1.1)]
        print(f"{name:58s} {100 * u[i]:8.2f}   {TBF[i]:4.1f}   {100 * at11:8.2f}   "
              f"{u[-1] / u[i]:8.2f}   {sub[i]['strouhal']:6.2f}")
        for r in sub:
            out.append({"variant": name, "tbf": r["tbf"], "speed": r["speed"],
                        "tail_amplitude_earth": r["tail_amplitude_earth"],
                        "strouhal": r["strouhal"], "converged": r["converged"]})
    if args.only and Path(args.out).exists():
        # Keep the other variants' rows, in the order of VARIANTS.
        with open(args.out, newline="") as f:
            kept = list(csv.DictReader(f))
        new = {r["variant"] for r in out}
        rows_of = {name: [r for r in kept + out if r["variant"] == name
                          and (name in new) == (r in out)]
                   for name, _ in VARIANTS}
        out = [r for name, _ in VARIANTS for r in rows_of[name]]
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    with open(args.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(out[0]))
        w.writeheader()
        w.writerows(out)


if __name__ == "__main__":
    main()
