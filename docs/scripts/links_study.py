"""Speed, cost of transport and Strouhal number against the number of tail
links n = 1 to 8, through the archives fish<n>links.fmu (fish.fmu for
n = 2), at the defaults (1 Hz, 0.74 m, 6 V) and at the servo limit
(2.8 Hz), with the data-sheet servos and with ideal servos; writes
docs/data/links_study.csv and prints the table of
docs/model/tail-links.md (docs/MODEL.md, section 13).

Every n has the same fish: the paper's 0.44 m head and a 0.30 m, 0.25 kg
tail in n equal links (fish.fmu's own links, 0.15 kg and 0.10 kg, are made
equal here, 0.125 kg each, so that only n changes; its own row is the
sweep's). Each run is measured as the sweep measures it (sweep.Settings
with the adaptive integrator at 1e-6: speeds settled to 0.2 %, at most
240 s), but sampled 200 times per cycle instead of 20: the powers of a
saturating servo have strong harmonics, and 20 samples alias their means
(3 links at 2.8 Hz: shaft power -0.008 W from 20 samples, 0.194 W from 200
and from 400; electrical power 9.78 W against 9.34 W). Cost of transport COT = P / (m g U) with the 4.5 kg body mass and
P the electrical power of all servos (data-sheet servos; an ideal servo
has no motor) or the mechanical power of their output shafts (both);
St = f A / U with A the trailing edge's excursion across the path in the
earth frame.

    .venv/bin/python docs/scripts/links_study.py

builds the archives for linux64 with the packager first (quick when they
are up to date).
"""

import csv
import time
from math import nan
from pathlib import Path

from fishtools import sweep
from fishtools.analysis import cost_of_transport
from fishtools.fmu import REPO_ROOT, FishFMU, build_fmu

LINKS = range(1, 9)
POINTS = [("defaults", 1.0), ("servo limit", 2.8)]
MASS, GRAVITY = 4.5, 9.81
OUT = REPO_ROOT / "docs" / "data" / "links_study.csv"


def archive(n: int) -> Path:
    return build_fmu(links=n, platforms=["linux64"])


def main() -> None:
    settings = sweep.Settings(integrator_tolerance=1e-6, min_samples=200)
    rows = []
    t0 = time.perf_counter()
    for n in LINKS:
        path = archive(n)
        params = {}
        if n == 2:
            params = {"link1_mass": 0.125, "link2_mass": 0.125}
        with FishFMU(path) as fish:
            for servos, ideal in (("data sheet", False), ("ideal", True)):
                for name, tbf in POINTS:
                    values = dict(params, ideal_servo=1.0 if ideal else 0.0)
                    point = sweep.Point(tbf, 0.74, 6.0, tuple(sorted(values.items())))
                    r = sweep.steady_speed(fish, point, settings)
                    rows.append({
                        "links": n,
                        "servos": servos,
                        "point": name,
                        "tbf": tbf,
                        "speed": r["speed"],
                        "speed_cm_s": r["speed_cm_s"],
                        "converged": r["converged"],
                        "strouhal": r["strouhal"],
                        "tail_amplitude_earth": r["tail_amplitude_earth"],
                        "electrical_power": r["electrical_power"] if not ideal else nan,
                        "shaft_power": r["shaft_power"],
                        "cost_of_transport": cost_of_transport(
                            r["electrical_power"], MASS, GRAVITY, r["speed"])
                        if not ideal else nan,
                        "cost_of_transport_shaft": cost_of_transport(
                            r["shaft_power"], MASS, GRAVITY, r["speed"]),
                    })
                    print(f"{n} links, {servos}, {name}: {r['speed_cm_s']:.2f} cm/s, "
                          f"St {r['strouhal']:.3f}, shaft {r['shaft_power']:.2f} W",
                          flush=True)
    elapsed = time.perf_counter() - t0
    with open(OUT, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"\n{len(rows)} runs in {elapsed:.0f} s; wrote {OUT.relative_to(REPO_ROOT)}\n")
    print("| n | servos | point | speed [cm/s] | St | A [cm] | P_el [W] | COT_el | "
          "P_shaft [W] | COT_shaft |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['links']} | {r['servos']} | {r['point']} ({r['tbf']} Hz) | "
              f"{r['speed_cm_s']:.2f} | {r['strouhal']:.3f} | "
              f"{100 * r['tail_amplitude_earth']:.2f} | {r['electrical_power']:.2f} | "
              f"{r['cost_of_transport']:.3f} | {r['shaft_power']:.3f} | "
              f"{r['cost_of_transport_shaft']:.4f} |")


if __name__ == "__main__":
    main()
