"""The operating region: steady speed over tail-beat frequency x wavelength
(x servo voltage), the seed paper's Fig. 5a.

``python -m fishtools.sweep [--fmu PATH] [--tbf START STOP STEP]
[--wavelength M ...] [--servo-voltage V ...] [--set NAME=VALUE ...] [--workers N]
[--scheduler ADDRESS] [--out DIR] [--integrator default|rk4|ros34pw2|dopri5]
[--integrator-tolerance TOL]``

Each grid point is one run of fish.fmu from rest. The run goes on window
by window, each window a whole number of tail-beat cycles (about 2 s); the
speed of a window is the head's straight-line progress over it divided by
its duration, which removes the lateral recoil at the beat frequency. The
run stops when the speed has settled: the change between windows, and the
change still to come estimated from the geometric decay of those changes
(Aitken), are below ``rtol`` of the speed (or ``atol``), or at ``t_max``
(then the row says ``converged = 0``).

The runs use the FMU's default integrator (``--integrator default``);
``--integrator rk4`` runs them with the reference setting, RK4 at 1 ms,
and ``ros34pw2`` and ``dopri5`` with the other integrators
(:data:`INTEGRATORS`). What each costs and how close their peaks are:
BENCHMARKS.md ("The sweep", ``benches/sweep_time.py``).

Work is split into chunks; each chunk opens one FMU2Slave and resets it
between its runs (the pattern of fmpy's parameter_variation example). By
default the chunks run in parallel in local processes, one per core; with
``--scheduler ADDRESS`` they run on that Dask cluster instead (its workers
need fishtools, fmpy and numpy importable: ``pip install ./python``); the
FMU is sent to the workers as bytes, so they need no shared file system.
Both give the same numbers: each run starts from Reset and nothing depends
on which worker runs it.

Writes ``sweep.csv`` (one row per point), ``fig5a.png`` (speed against
TBF, one curve per wavelength, peaks marked) and ``heatmap.png``.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from .analysis import body_length, excursion_across_path
from .fmu import REPO_ROOT, FishFMU, fmu_from_bytes, resolve_fmu

#: The default grid: TBF 0.1 to 2.8 Hz in 0.1 Hz steps (the paper's range)
#: and five wavelengths around one body length (0.74 m).
DEFAULT_TBF = tuple(round(0.1 * k, 1) for k in range(1, 29))
DEFAULT_WAVELENGTHS = (0.5, 0.6, 0.74, 0.9, 1.1)

#: The seed paper's reported peak (Fig. 5a): 17.3 cm/s near 1.1 Hz.
PAPER_PEAK = (1.1, 0.173)


@dataclass(frozen=True)
class Point:
    """One operating point: the FMU's inputs tbf [Hz], wavelength [m] and
    servo_voltage [V], and ``params``, start values of parameters that
    differ from the FMU's defaults, as ``((name, value), ...)`` (the
    calibration's trial values; empty for a plain sweep)."""

    tbf: float
    wavelength: float
    servo_voltage: float = 6.0
    params: tuple = ()


@dataclass(frozen=True)
class Settings:
    """How a steady speed is measured (see the module doc)."""

    window: float = 2.0  #: target window length [s] (rounded to whole cycles, at least one)
    t_min: float = 10.0  #: no verdict before this time [s]
    t_max: float = 240.0  #: give up (converged = 0) at this time [s]
    rtol: float = 0.002  #: relative tolerance on the speed
    atol: float = 1e-4  #: absolute tolerance on the speed [m/s]
    max_sample: float = 0.05  #: longest communication step [s]
    min_samples: int = 20  #: fewest communication steps per cycle
    #: The FMU's parameter ``tolerance``: ``None`` keeps its default (its
    #: adaptive DOPRI5); 0 selects RK4 at ``internal_step`` (the reference
    #: setting); > 0 an adaptive integrator with this relative tolerance
    #: (DOPRI5, or ROS34PW2 with ``implicit_servos``).
    integrator_tolerance: float | None = None
    #: The FMU's parameter ``implicit_servos`` (with ``integrator_tolerance``
    #: > 0): the linearly implicit ROS34PW2 instead of DOPRI5.
    implicit_servos: bool = False
    #: The FMU's parameter ``max_step`` [s] of the adaptive integrators; 0
    #: keeps the FMU's default.
    max_step: float = 0.0

    def fmu_values(self) -> dict:
        """The FMU parameters that select the integrator, by name (empty
        for the FMU's default)."""
        if self.integrator_tolerance is None:
            return {}
        values = {"tolerance": self.integrator_tolerance}
        if self.integrator_tolerance <= 0.0:
            return values
        if self.implicit_servos:
            values["implicit_servos"] = True
        if self.max_step > 0.0:
            values["max_step"] = self.max_step
        return values


#: The integrators the command line offers (``--integrator``), as
#: :class:`Settings` fields: ``default`` the FMU's own (DOPRI5 at its
#: default tolerance), ``rk4`` the reference setting (RK4 at 1 ms),
#: ``ros34pw2`` the linearly implicit one at rtol 3e-4 and ``dopri5`` the
#: explicit adaptive one at 1e-6 (BENCHMARKS.md, "The sweep").
INTEGRATORS = {
    "default": {},
    "rk4": {"integrator_tolerance": 0.0},
    "ros34pw2": {"integrator_tolerance": 3e-4, "implicit_servos": True, "max_step": 0.01},
    "dopri5": {"integrator_tolerance": 1e-6},
}
DEFAULT_INTEGRATOR = "default"


def grid(tbfs, wavelengths, voltages=(6.0,), params: dict | None = None) -> list[Point]:
    """Every combination, ordered by voltage, wavelength, then TBF, each
    with the parameter start values ``params``."""
    fixed = tuple(sorted((params or {}).items()))
    return [Point(float(f), float(lam), float(v), fixed)
            for v in voltages for lam in wavelengths for f in tbfs]


def steady_speed(fish: FishFMU, point: Point, settings: Settings = Settings()) -> dict:
    """Runs ``point`` from Reset until its speed settles; returns its row
    as a dict: the CSV's :data:`COLUMNS` (speed [m/s], tail amplitude [m],
    electrical power [W] over the last window, and how the run ended) and
    ``shaft_power``, the mean mechanical power at the servos' shafts [W]
    over the last window, which the CSV does not carry:
    docs/scripts/links_study.py reads it from here, sampling 200 times
    per cycle (``Settings.min_samples``), where the means of a saturating
    servo's powers do not alias as they do at the sweep's 20."""
    if not (point.tbf > 0.0):
        raise ValueError(f"tbf = {point.tbf} Hz: a steady speed needs tail beats")
    period = 1.0 / point.tbf
    n_steps = max(settings.min_samples, math.ceil(period / settings.max_sample))
    h = period / n_steps
    cycles = max(1, round(settings.window / period))
    values = {"tbf": point.tbf, "wavelength": point.wavelength,
              "servo_voltage": point.servo_voltage, **settings.fmu_values(),
              **dict(point.params)}
    fish.start(values)
    names = ["x", "y", "tail_tip_lateral", "electrical_power", "tail_tip_x", "tail_tip_y",
             "shaft_power"]
    read = fish.reader(names)
    speeds: list[float] = []
    pos = fish.get(["x", "y"])
    k = 0  # cycles done; times are k * period, never accumulated
    converged, remaining = False, math.inf
    while True:
        lateral, power, tip_earth, shaft = [], [], [], []
        for _ in range(cycles):
            t0 = k * period
            for j in range(n_steps):
                fish.time = t0 + j * h
                fish.step(h)
                x, y, tip, p, tx, ty, ps = read()
                lateral.append(tip)
                power.append(p)
                shaft.append(ps)
                tip_earth.append((tx, ty))
            k += 1
        fish.time = k * period
        new = np.array([x, y])
        progress = new - pos  # the head's displacement over whole cycles
        speed = float(np.hypot(*progress) / (cycles * period))
        pos = new
        speeds.append(speed)
        t = fish.time
        if len(speeds) >= 3 and t >= settings.t_min:
            d1, d0 = speeds[-1] - speeds[-2], speeds[-2] - speeds[-3]
            r = d1 / d0 if d0 != 0.0 else 0.0
            if 0.0 < r < 1.0:
                remaining = d1 * r / (1.0 - r)  # Aitken: the sum of the changes to come
            elif r >= 1.0:
                remaining = math.inf  # not settling yet
            else:
                remaining = abs(d1)  # alternating or flat: the last change bounds it
            tol = settings.rtol * abs(speed) + settings.atol
            if abs(d1) <= tol and abs(remaining) <= tol:
                converged = True
                break
        if t >= settings.t_max:
            break
    amplitude = float(np.ptp(lateral))
    amplitude_earth = excursion_across_path(*np.array(tip_earth).T, direction=progress)
    row = asdict(point)
    row.pop("params")
    row.update(dict(point.params))
    row.update(
        speed=speed,
        speed_cm_s=100.0 * speed,
        speed_remaining=float(remaining) if math.isfinite(remaining) else float("nan"),
        converged=int(converged),
        t_end=fish.time,
        tail_amplitude=amplitude,
        tail_amplitude_earth=amplitude_earth,
        strouhal=point.tbf * amplitude_earth / speed if speed > 0 else float("nan"),
        electrical_power=float(np.mean(power)),
        shaft_power=float(np.mean(shaft)),
    )
    return row


def run_chunk(indexed_points, fmu_source, settings: Settings = Settings()) -> list:
    """Runs ``[(i, point), ...]`` on one FMU2Slave (Reset between runs);
    returns ``[(i, row), ...]``. ``fmu_source`` is a path or the FMU's
    bytes."""
    if isinstance(fmu_source, (bytes, bytearray)):
        fish = fmu_from_bytes(bytes(fmu_source), instance_name="sweep")
    else:
        fish = FishFMU(fmu_source, instance_name="sweep")
    try:
        return [(i, steady_speed(fish, p, settings)) for i, p in indexed_points]
    finally:
        fish.close()


def chunks_of(points: list[Point], n_chunks: int) -> list[list]:
    """``n_chunks`` interleaved chunks of ``(index, point)``: every chunk
    gets low and high frequencies alike, which balances the load (low
    frequencies settle slowest)."""
    n_chunks = max(1, min(n_chunks, len(points)))
    indexed = list(enumerate(points))
    return [indexed[c::n_chunks] for c in range(n_chunks)]


def sweep(points: list[Point], fmu=None, settings: Settings = Settings(),
          workers: int | None = None, scheduler: str | None = None,
          progress: bool | None = None, chunks_per_worker: int = 4) -> list[dict]:
    """Steady speed at every point, in the order of ``points``.

    ``workers`` local processes (default: one per core; 0 runs in this
    process), or the Dask cluster at ``scheduler``. ``progress``: a tqdm
    bar (None: only on a terminal)."""
    from tqdm import tqdm

    path = resolve_fmu(fmu)
    rows: list = [None] * len(points)
    bar = tqdm(total=len(points), unit="run", disable=None if progress is None else not progress)
    try:
        if scheduler is not None:
            from dask.distributed import Client
            from dask.distributed import as_completed as dask_completed

            with Client(scheduler) as client:
                n = max(1, sum(client.nthreads().values()))
                data = client.scatter(path.read_bytes(), broadcast=True)
                futures = [client.submit(run_chunk, chunk, data, settings, pure=False)
                           for chunk in chunks_of(points, n * chunks_per_worker)]
                for future in dask_completed(futures):
                    for i, row in future.result():
                        rows[i] = row
                        bar.update(1)
        elif workers == 0:
            for chunk in chunks_of(points, 1):
                for i, row in run_chunk(chunk, str(path), settings):
                    rows[i] = row
                    bar.update(1)
        else:
            n = workers or os.cpu_count() or 1
            with ProcessPoolExecutor(max_workers=n, mp_context=get_context("spawn")) as pool:
                futures = [pool.submit(run_chunk, chunk, str(path), settings)
                           for chunk in chunks_of(points, n * chunks_per_worker)]
                for future in as_completed(futures):
                    for i, row in future.result():
                        rows[i] = row
                        bar.update(1)
    finally:
        bar.close()
    return rows


# ---- results ------------------------------------------------------------------

COLUMNS = ("tbf", "wavelength", "servo_voltage", "speed", "speed_cm_s",
           "body_lengths_per_second", "speed_remaining", "converged", "t_end",
           "tail_amplitude", "tail_amplitude_earth", "strouhal", "electrical_power")


def write_csv(rows: list[dict], path: Path, body_length: float) -> None:
    """The grid as CSV, one row per point (SI units; speed also in cm/s
    and body lengths per second)."""
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for row in rows:
            w.writerow({**row, "body_lengths_per_second": row["speed"] / body_length})


def peaks(rows: list[dict]) -> dict:
    """``{(servo_voltage, wavelength): row of the fastest TBF}``."""
    best: dict = {}
    for row in rows:
        key = (row["servo_voltage"], row["wavelength"])
        if key not in best or row["speed"] > best[key]["speed"]:
            best[key] = row
    return best


def curves(rows: list[dict]) -> dict:
    """``{(servo_voltage, wavelength): (tbf array, speed array)}``, by TBF."""
    out: dict = {}
    for row in rows:
        out.setdefault((row["servo_voltage"], row["wavelength"]), []).append(
            (row["tbf"], row["speed"]))
    return {k: tuple(np.array(c) for c in zip(*sorted(v))) for k, v in out.items()}


def plot_fig5a(rows: list[dict], path: Path) -> None:
    """Speed against TBF, one curve per wavelength (one panel per servo
    voltage), each peak marked, and the paper's reported peak."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = curves(rows)
    top = peaks(rows)
    voltages = sorted({v for v, _ in data})
    fig, axes = plt.subplots(1, len(voltages), figsize=(7 * len(voltages), 5),
                             squeeze=False, layout="constrained")
    for ax, v in zip(axes[0], voltages):
        for n, lam in enumerate(sorted(lam for vv, lam in data if vv == v)):
            f, u = data[(v, lam)]
            color = f"C{n}"
            p = top[(v, lam)]
            ax.plot(f, 100 * u, "-o", ms=3, color=color,
                    label=f"wavelength {lam:g} m: peak {100 * p['speed']:.1f} cm/s "
                          f"at {p['tbf']:g} Hz")
            ax.plot(p["tbf"], 100 * p["speed"], "v", ms=10, color=color, mec="k")
        ax.plot(*(PAPER_PEAK[0], 100 * PAPER_PEAK[1]), "k*", ms=12,
                label="seed paper's peak (17.3 cm/s, 1.1 Hz)")
        ax.set_xlabel("tail-beat frequency [Hz]")
        ax.set_ylabel("steady speed [cm/s]")
        ax.set_title(f"steady speed, servo_voltage {v:g} V (peaks marked)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_heatmap(rows: list[dict], path: Path) -> None:
    """Steady speed over TBF x wavelength (one panel per servo voltage)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    voltages = sorted({r["servo_voltage"] for r in rows})
    fig, axes = plt.subplots(1, len(voltages), figsize=(7 * len(voltages), 4.5),
                             squeeze=False, layout="constrained")
    for ax, v in zip(axes[0], voltages):
        sub = [r for r in rows if r["servo_voltage"] == v]
        fs = sorted({r["tbf"] for r in sub})
        lams = sorted({r["wavelength"] for r in sub})
        z = np.full((len(lams), len(fs)), np.nan)
        for r in sub:
            z[lams.index(r["wavelength"]), fs.index(r["tbf"])] = 100 * r["speed"]
        # One row per wavelength, equally tall whatever their spacing.
        rows_y = np.arange(len(lams))
        mesh = ax.pcolormesh(fs, rows_y, z, shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=ax, label="steady speed [cm/s]")
        for (vv, lam), p in peaks(sub).items():
            ax.plot(p["tbf"], lams.index(lam), "wv", mec="k")
        ax.set_yticks(rows_y, [f"{lam:g}" for lam in lams])
        ax.set_xlabel("tail-beat frequency [Hz]")
        ax.set_ylabel("wavelength [m]")
        ax.set_title(f"servo_voltage {v:g} V (v: fastest TBF per wavelength)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def frange(start: float, stop: float, step: float) -> list[float]:
    """start, start + step, ... up to stop inclusive (rounded to 1e-9)."""
    n = int(math.floor((stop - start) / step + 1e-9))
    return [round(start + k * step, 9) for k in range(n + 1)]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m fishtools.sweep",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", help="the FMU (default: $FISH_FMU, else target/fmu/fish.fmu)")
    parser.add_argument("--tbf", nargs=3, type=float, metavar=("START", "STOP", "STEP"),
                        default=(0.1, 2.8, 0.1), help="TBF grid [Hz] (default: 0.1 2.8 0.1)")
    parser.add_argument("--wavelength", nargs="+", type=float, default=list(DEFAULT_WAVELENGTHS),
                        help="wavelengths [m] (default: 0.5 0.6 0.74 0.9 1.1)")
    parser.add_argument("--servo-voltage", nargs="+", type=float, default=[6.0],
                        help="servo supply voltages [V] (default: 6)")
    parser.add_argument("--set", nargs="*", default=[], metavar="NAME=VALUE",
                        help="parameter start values for every run (default: the FMU's)")
    parser.add_argument("--workers", type=int, help="local processes (default: one per core)")
    parser.add_argument("--scheduler", help="address of a Dask scheduler to run on instead")
    parser.add_argument("--out", default=str(REPO_ROOT / "target" / "fishtools"),
                        help="output folder (default: target/fishtools in the repository)")
    parser.add_argument("--t-max", type=float, default=Settings.t_max,
                        help=f"longest run [s] (default: {Settings.t_max:g})")
    parser.add_argument("--rtol", type=float, default=Settings.rtol,
                        help=f"relative tolerance of the steady speed (default: {Settings.rtol:g})")
    parser.add_argument("--integrator", choices=list(INTEGRATORS), default=DEFAULT_INTEGRATOR,
                        help=f"the FMU's integrator for the runs (default: {DEFAULT_INTEGRATOR}, "
                             "the FMU's own; rk4: the reference setting, RK4 at 1 ms; "
                             "ros34pw2 at rtol 3e-4; dopri5 at 1e-6)")
    parser.add_argument("--integrator-tolerance", type=float,
                        help="the relative tolerance of an adaptive --integrator "
                             "(default: the FMU's for default, 3e-4 for ros34pw2, 1e-6 for dopri5)")
    args = parser.parse_args(argv)

    try:
        params = {name.strip(): float(value) for name, _, value in
                  (item.partition("=") for item in args.set)}
    except ValueError:
        print(f"error: --set takes NAME=VALUE, got {args.set}", file=sys.stderr)
        return 2
    points = grid(frange(*args.tbf), args.wavelength, args.servo_voltage, params)
    integrator = dict(INTEGRATORS[args.integrator])
    if args.integrator_tolerance is not None:
        if args.integrator == "rk4" or not args.integrator_tolerance > 0.0:
            print("error: --integrator-tolerance takes a tolerance > 0 for an adaptive "
                  "--integrator (default, ros34pw2 or dopri5)", file=sys.stderr)
            return 2
        integrator["integrator_tolerance"] = args.integrator_tolerance
    settings = Settings(t_max=args.t_max, rtol=args.rtol, **integrator)
    try:
        fmu = resolve_fmu(args.fmu)
    except FileNotFoundError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    where = f"the Dask cluster at {args.scheduler}" if args.scheduler else \
        f"{args.workers or os.cpu_count()} local processes"
    print(f"{len(points)} runs on {where} ({fmu}), integrator {args.integrator}"
          + (f" at rtol {settings.integrator_tolerance:g}" if settings.integrator_tolerance else ""))
    t0 = time.perf_counter()
    rows = sweep(points, fmu, settings, workers=args.workers, scheduler=args.scheduler)
    elapsed = time.perf_counter() - t0

    with FishFMU(fmu) as fish:
        length = body_length({name: fish.start_value(name) for name in fish.variables
                              if name == "head_length" or name.startswith("link")})
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    write_csv(rows, out / "sweep.csv", length)
    plot_fig5a(rows, out / "fig5a.png")
    plot_heatmap(rows, out / "heatmap.png")
    print(f"{len(points)} runs in {elapsed:.0f} s -> {out / 'sweep.csv'}, "
          f"{out / 'fig5a.png'}, {out / 'heatmap.png'}")
    unsettled = sum(1 for r in rows if not r["converged"])
    if unsettled:
        print(f"{unsettled} runs had not settled to rtol {settings.rtol:g} by "
              f"{settings.t_max:g} s (converged = 0 in the CSV)")
    for (v, lam), p in sorted(peaks(rows).items()):
        print(f"  {v:g} V, wavelength {lam:g} m: peak {100 * p['speed']:.2f} cm/s "
              f"({p['speed'] / length:.3f} L/s) at {p['tbf']:g} Hz, Strouhal number "
              f"{p['strouhal']:.2f} (earth-frame TE excursion "
              f"{100 * p['tail_amplitude_earth']:.1f} cm)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
