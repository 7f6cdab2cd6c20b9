"""Diving: a ballast step makes fish.fmu sink, and the heave physics it
must obey.

``python -m fishtools.dive [--fmu PATH] [--ballast KG] [--t-on S]
[--hold S] [--stop-time S] [--rest] [--linear-damping C] [--out DIR]``

Protocol: ballast 0 until ``t_on``, then ``ballast`` kg for ``hold``
seconds, then 0 again (neutral buoyancy), while the fish swims at the
default inputs (or rests with ``--rest``: amplitude_scale = 0, no tail
motion).

What the physics says (the head's heave, body axis z down; see
:func:`fishtools.analysis.heave_model`): with ballast m_b the net weight
m_b g is balanced at the terminal sink rate w_t where
``k w_t^2 + c w_t = m_b g``, ``k = (1/2) rho Cd_c pi a b`` the head's
cross-flow heave drag and c the linear damping (0 by default). After the
ballast returns to 0 the fish is neutrally buoyant and coasts:
``M dw/dt = -c w - k w^2``. With c = 0 (the default) w decays as 1/t and
the depth keeps creeping, logarithmically: a quadratic drag alone never
stops the drift at a finite depth. With c > 0 the depth settles at
``z_release + (M/k) ln(1 + k w_release / c)``.

Writes ``dive.csv`` and ``dive.png`` (depth and heave velocity against the
one-degree-of-freedom heave model, and pitch) and prints the comparison.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path

import numpy as np

from . import analysis
from .fmu import REPO_ROOT, FishFMU

#: Parameters the heave model needs (start values read from the FMU).
HEAVE_PARAMETERS = ("head_length", "body_mass", "link1_mass", "link2_mass",
                    "water_density", "head_cross_flow_coefficient", "linear_damping",
                    "gravity")


def dive(fmu=None, ballast: float = 0.1, t_on: float = 2.0, hold: float = 10.0,
         stop_time: float = 60.0, rest: bool = False, linear_damping: float | None = None,
         step: float = 0.01) -> dict:
    """Runs the ballast protocol; returns arrays "time", "z", "w", "pitch",
    "u", "ballast" and the parameters in force ("params")."""
    start = {} if linear_damping is None else {"linear_damping": linear_damping}
    if rest:
        start["amplitude_scale"] = 0.0
    with FishFMU(fmu, instance_name="dive") as fish:
        params = {n: fish.start_value(n) for n in HEAVE_PARAMETERS}
        params.update({k: v for k, v in start.items() if k in params})
        fish.start({**start, "ballast": 0.0})
        n = round(stop_time / step)
        on, off = round(t_on / step), round((t_on + hold) / step)
        log = {k: np.empty(n + 1) for k in ("time", "z", "w", "pitch", "u", "ballast")}
        log["time"][0] = 0.0
        log["z"][0], log["w"][0], log["pitch"][0], log["u"][0] = fish.get(["z", "w", "pitch", "u"])
        log["ballast"][0] = 0.0
        for i in range(n):
            b = ballast if on <= i < off else 0.0
            fish.set({"ballast": b})
            fish.time = i * step
            fish.step(step)
            log["time"][i + 1] = (i + 1) * step
            log["z"][i + 1], log["w"][i + 1], log["pitch"][i + 1], log["u"][i + 1] = \
                fish.get(["z", "w", "pitch", "u"])
            log["ballast"][i + 1] = b
    log["params"] = params
    log["t_on"], log["t_off"] = on * step, off * step
    log["ballast_mass"] = ballast
    return log


def heave_prediction(log: dict, dt: float = 1e-3) -> tuple[np.ndarray, np.ndarray]:
    """The one-degree-of-freedom heave model driven by the same ballast
    schedule, integrated by classical RK4 with step ``dt``:
    ``(body_mass + m_b + k2 rho V) dw/dt = m_b g - c w - k |w| w``,
    ``dz/dt = w``. Returns (w, z) at the log's times."""
    p = log["params"]
    t_out = log["time"]
    g = p["gravity"]
    z0, w0 = float(log["z"][0]), 0.0
    ts = np.arange(0.0, t_out[-1] + 0.5 * dt, dt)
    ws, zs = np.empty_like(ts), np.empty_like(ts)
    w, z = w0, z0
    b_on = log["ballast_mass"]
    models = {b_on: analysis.heave_model(p, b_on), 0.0: analysis.heave_model(p, 0.0)}
    for i, t in enumerate(ts):
        ws[i], zs[i] = w, z
        b = b_on if log["t_on"] <= t + 1e-12 < log["t_off"] else 0.0
        h = models[b]

        def f(wv):
            return (b * g - h.c * wv - h.k * abs(wv) * wv) / h.mass

        k1 = f(w)
        k2 = f(w + 0.5 * dt * k1)
        k3 = f(w + 0.5 * dt * k2)
        k4 = f(w + dt * k3)
        # z follows w exactly for this scalar ODE (Simpson on the stages).
        z += dt / 6.0 * (w + 2 * (w + 0.5 * dt * k1) + 2 * (w + 0.5 * dt * k2) + (w + dt * k3))
        w += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return np.interp(t_out, ts, ws), np.interp(t_out, ts, zs)


def report(log: dict) -> dict:
    """Measured against predicted: the sink rate at the end of the ballast
    phase, and the coast after it."""
    p = log["params"]
    t, w, z = log["time"], log["w"], log["z"]
    b = log["ballast_mass"]
    sinking = analysis.heave_model(p, b)
    w_t = sinking.terminal_velocity(b * p["gravity"])
    i_off = int(np.searchsorted(t, log["t_off"]))
    coast = analysis.heave_model(p, 0.0)
    w0, z0 = float(w[i_off]), float(z[i_off])
    w_pred, dz_pred = coast.coast(w0, t[i_off:] - t[i_off])
    return {
        "terminal_predicted": w_t,
        "terminal_measured": float(w[i_off]),
        "release_depth": z0,
        "end_depth": float(z[-1]),
        "end_w_measured": float(w[-1]),
        "end_w_predicted": float(w_pred[-1]),
        "end_depth_predicted": z0 + float(dz_pred[-1]),
        "settled_depth_predicted": z0 + coast.settled_depth_change(w0),
        "k": sinking.k,
        "mass_sinking": sinking.mass,
        "mass_coasting": coast.mass,
        "c": coast.c,
    }


def plot(log: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    w_pred, z_pred = heave_prediction(log)
    t = log["time"]
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True, layout="constrained")
    for ax in axes:
        ax.axvspan(log["t_on"], log["t_off"], color="0.9", label="ballast on")
    axes[0].plot(t, log["z"], label="fish.fmu")
    axes[0].plot(t, z_pred, "--", label="1-DOF heave model")
    axes[0].invert_yaxis()
    axes[0].set_ylabel("depth z [m] (down)")
    axes[1].plot(t, 100 * log["w"], label="fish.fmu")
    axes[1].plot(t, 100 * w_pred, "--", label="1-DOF heave model")
    axes[1].set_ylabel("heave w [cm/s]")
    axes[2].plot(t, np.degrees(log["pitch"]), label="pitch")
    axes[2].set_ylabel("pitch [deg]")
    axes[2].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    fig.suptitle(f"ballast step of {1000 * log['ballast_mass']:g} g "
                 f"from {log['t_on']:g} to {log['t_off']:g} s")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m fishtools.dive",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", help="the FMU (default: $FISH_FMU, else target/fmu/fish.fmu)")
    parser.add_argument("--ballast", type=float, default=0.1, help="ballast step [kg] (default 0.1)")
    parser.add_argument("--t-on", type=float, default=2.0, help="ballast on at [s]")
    parser.add_argument("--hold", type=float, default=10.0, help="ballast held for [s]")
    parser.add_argument("--stop-time", type=float, default=60.0, help="[s]")
    parser.add_argument("--rest", action="store_true", help="no tail motion (amplitude_scale 0)")
    parser.add_argument("--linear-damping", type=float,
                        help="linear damping [N s/m] (default: the FMU's, 0)")
    parser.add_argument("--out", default=str(REPO_ROOT / "target" / "fishtools"),
                        help="output folder (default: target/fishtools in the repository)")
    args = parser.parse_args(argv)
    log = dive(args.fmu, args.ballast, args.t_on, args.hold, args.stop_time, args.rest,
               args.linear_damping)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    keys = ["time", "z", "w", "pitch", "u", "ballast"]
    with open(out / "dive.csv", "w", newline="") as f:
        wr = csv.writer(f)
        wr.writerow(keys)
        wr.writerows(zip(*(log[k] for k in keys)))
    plot(log, out / "dive.png")
    r = report(log)
    print(f"sink rate with {1000 * args.ballast:g} g of ballast: "
          f"{100 * r['terminal_measured']:.3f} cm/s (heave drag k = {r['k']:.2f} kg/m, "
          f"c = {r['c']:g} N s/m predict {100 * r['terminal_predicted']:.3f} cm/s)")
    print(f"released at {r['release_depth']:.3f} m; at {log['time'][-1]:g} s: depth "
          f"{r['end_depth']:.3f} m (coast model {r['end_depth_predicted']:.3f} m), "
          f"w {100 * r['end_w_measured']:.3f} cm/s (model {100 * r['end_w_predicted']:.3f} cm/s)")
    if math.isfinite(r["settled_depth_predicted"]):
        print(f"predicted settled depth {r['settled_depth_predicted']:.3f} m")
    else:
        print("with no linear damping the depth creeps on as (M/k) ln(1 + k w0 t / M); "
              "try --linear-damping 2 for a finite settled depth")
    print(f"-> {out / 'dive.csv'}, {out / 'dive.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
