"""The default operating-region sweep (140 runs) timed with each of its
integrators, alternately, and their rows compared (the target: under 5 s
wall on the 2-core machine with the FMU's default integrator, the same
peaks to 0.01 cm/s as the reference setting).

    .venv/bin/python benches/sweep_time.py [--fmu PATH] [--reps 3]
        [--integrators default rk4] [--reference DIR] [--out DIR]

Each repetition runs ``python -m fishtools.sweep --integrator NAME`` once
per integrator, in turn, as a user would (a new process: imports, the
worker processes, the runs, the CSV and both plots), so that both see the
same machine load. Prints, per integrator, the median and least wall time
and the median CPU time of the whole command (children included), the
ratios to the last integrator named (by default rk4, the reference
setting, RK4 at 1 ms) from the medians, and how its rows compare with the last
one's: the largest difference of a steady speed, the rows that stopped at
another window, and the five peaks. With ``--reference DIR`` (a
``sweep.csv`` made by ``python -m fishtools.sweep --integrator rk4 --set
internal_step=0.00025 --out DIR``, RK4 at a quarter of the default step)
every integrator's rows are also compared with that one.
"""

from __future__ import annotations

import argparse
import csv
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run_once(fmu: str, integrator: str, out: Path) -> tuple[float, float]:
    """Wall and CPU seconds (this child and its workers) of one sweep."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "fishtools.sweep", "--fmu", fmu,
                    "--integrator", integrator, "--out", str(out)],
                   check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def read_rows(path: Path) -> list[dict]:
    with open(path) as f:
        return list(csv.DictReader(f))


def peaks(rows: list[dict]) -> dict:
    best: dict = {}
    for r in rows:
        key = float(r["wavelength"])
        if key not in best or float(r["speed"]) > float(best[key]["speed"]):
            best[key] = r
    return best


def compare(rows: list[dict], base: list[dict]) -> str:
    """The largest speed difference [cm/s], the rows stopped at another
    window, and the peak differences [cm/s] (with their TBFs)."""
    assert [(r["tbf"], r["wavelength"]) for r in rows] == \
        [(r["tbf"], r["wavelength"]) for r in base]
    diff = max(abs(float(a["speed_cm_s"]) - float(b["speed_cm_s"])) for a, b in zip(rows, base))
    other_window = sum(1 for a, b in zip(rows, base) if a["t_end"] != b["t_end"])
    pa, pb = peaks(rows), peaks(base)
    parts = []
    for lam in sorted(pb):
        a, b = pa[lam], pb[lam]
        d = float(a["speed_cm_s"]) - float(b["speed_cm_s"])
        where = a["tbf"] if a["tbf"] == b["tbf"] else f"{a['tbf']} against {b['tbf']}"
        parts.append(f"{lam:g} m: {d:+.4f} at {where} Hz")
    return (f"largest speed difference {diff:.4f} cm/s, {other_window} of {len(rows)} rows "
            f"stopped at another window; peaks: " + ", ".join(parts))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="benches/sweep_time.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default=os.environ.get("FISH_FMU", str(ROOT / "target/fmu/fish.fmu")))
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--integrators", nargs="+", default=["default", "rk4"])
    ap.add_argument("--reference", help="folder of a sweep.csv to compare every integrator with")
    ap.add_argument("--out", default=str(ROOT / "target" / "sweep_time"))
    args = ap.parse_args(argv)
    out = Path(args.out)
    times: dict = {name: [] for name in args.integrators}
    for rep in range(args.reps):
        for name in args.integrators:
            wall, cpu = run_once(args.fmu, name, out / name)
            times[name].append((wall, cpu))
            print(f"rep {rep + 1}: {name} {wall:.2f} s wall, {cpu:.2f} s CPU", flush=True)
    base_name = args.integrators[-1]
    base_wall = statistics.median(w for w, _ in times[base_name])
    base_cpu = statistics.median(c for _, c in times[base_name])
    base_rows = read_rows(out / base_name / "sweep.csv")
    reference = read_rows(Path(args.reference) / "sweep.csv") if args.reference else None
    print(f"load average before the summary: {os.getloadavg()[0]:.1f}")
    for name in args.integrators:
        walls = [w for w, _ in times[name]]
        cpu = statistics.median(c for _, c in times[name])
        wall = statistics.median(walls)
        print(f"{name}: wall median {wall:.2f} s (least {min(walls):.2f} s), CPU median "
              f"{cpu:.2f} s; against {base_name}: wall {wall / base_wall:.3f}, "
              f"CPU {cpu / base_cpu:.3f}")
        rows = read_rows(out / name / "sweep.csv")
        if name != base_name:
            print(f"  against {base_name}: {compare(rows, base_rows)}")
        if reference is not None:
            print(f"  against the reference: {compare(rows, reference)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
