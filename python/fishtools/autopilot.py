"""A heading and speed autopilot that makes fish.fmu follow waypoints.

``python -m fishtools.autopilot [--fmu PATH] [--waypoints X,Y ...]
[--speed U] [--radius R] [--t-max S] [--out DIR]``

The autopilot runs in Python and drives the FMU through fmpy's FMU2Slave,
every ``period`` seconds (default 0.1 s):

- Guidance: aim at the current waypoint, psi_d = atan2(y_w - y, x_w - x)
  (NED: x north, y east, yaw psi clockwise from north); a waypoint counts
  as reached inside ``radius`` of the head's origin, then the next one is
  the target.
- Heading: ``tail_offset = sat(K_psi e - K_r r_f, +-offset_max)``, e the
  heading error wrapped to [-pi, pi], r_f the mean yaw rate over the last
  tail-beat period. A positive tail_offset turns the fish toward positive
  yaw (the FMU's convention), so the sign of e is the sign of the command.
- Speed: ``tbf = sat(f_ff + K_u (U_d - U_f) + K_i int (U_d - U_f) dt,
  [tbf_min, tbf_max])`` with a feed-forward ``f_ff = U_d / stride``, U_f
  the head's progress speed over the last tail-beat period. The integral
  runs only within ``band`` of the set point and not while tbf is
  saturated (conditional integration against wind-up from the start at
  rest). tbf_max stays below
  the frequency of peak speed (about 2.3 Hz at 6 V with the data-sheet
  servo, see fishtools.sweep), beyond which more TBF means less speed and the loop's sign would flip.

Averaging over a tail-beat period removes the head's yaw and sway
oscillation at the beat frequency, which the controller must not chase.
Writes ``autopilot.csv`` and ``autopilot.png`` (path with waypoints and
acceptance circles; heading and speed against their set points; the
commands).
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .fmu import REPO_ROOT, FishFMU

#: A route of four legs of 3 to 4 m with turns of 90 to 135 degrees.
DEFAULT_WAYPOINTS = ((4.0, 0.0), (4.0, 3.0), (1.0, 3.0), (1.0, 0.5))


@dataclass(frozen=True)
class Gains:
    """Controller settings (defaults tuned on fish.fmu's defaults)."""

    period: float = 0.1  #: control period [s]
    k_psi: float = 2.0  #: tail_offset per rad of heading error [1]
    k_r: float = 0.5  #: tail_offset per rad/s of mean yaw rate [s]
    offset_max: float = 0.7  #: tail_offset limit [rad] (the FMU accepts 0.8)
    #: feed-forward speed per TBF [m]: steady speed / TBF at 6 V, 0.74 m with
    #: the data-sheet servo, 0.145 from 0.7 to 1.0 Hz (0.16 with the former
    #: servo constants, Kp 40 V/rad and J_r 0.02 kg m2)
    stride: float = 0.145
    k_u: float = 4.0  #: TBF per m/s of speed error [1/m]
    k_i: float = 1.5  #: TBF per m of integrated speed error [1/(m s)]
    band: float = 0.1  #: integrate only within this fraction of the set point [1]
    tbf_min: float = 0.3  #: [Hz]
    tbf_max: float = 1.3  #: [Hz], below the speed peak


def wrap(angle: float) -> float:
    """The angle in [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@dataclass
class Autopilot:
    """The controller's state between periods (see the module doc)."""

    waypoints: list
    speed: float = 0.15  #: speed set point U_d [m/s]
    radius: float = 0.3  #: acceptance radius [m]
    gains: Gains = field(default_factory=Gains)
    target: int = 0
    integral: float = 0.0
    tbf: float = 0.0

    def done(self) -> bool:
        return self.target >= len(self.waypoints)

    def update(self, x, y, yaw_mean, r_mean, speed_mean) -> tuple[float, float]:
        """One control period: returns (tbf, tail_offset). Advances the
        target when the head is inside the acceptance radius."""
        g = self.gains
        while not self.done():
            xw, yw = self.waypoints[self.target]
            if math.hypot(xw - x, yw - y) > self.radius:
                break
            self.target += 1
        if self.done():
            return 0.0, 0.0
        xw, yw = self.waypoints[self.target]
        e = wrap(math.atan2(yw - y, xw - x) - yaw_mean)
        offset = max(-g.offset_max, min(g.offset_max, g.k_psi * e - g.k_r * r_mean))
        err = self.speed - speed_mean
        raw = self.speed / g.stride + g.k_u * err + g.k_i * self.integral
        tbf = max(g.tbf_min, min(g.tbf_max, raw))
        # Conditional integration (anti-windup): only near the set point,
        # and not while saturated in the direction of the error.
        near = abs(err) < g.band * self.speed
        if near and (tbf == raw or (raw > g.tbf_max and err < 0)
                     or (raw < g.tbf_min and err > 0)):
            self.integral += err * g.period
        self.tbf = tbf
        return tbf, offset


def follow(waypoints, fmu=None, speed: float = 0.15, radius: float = 0.3,
           t_max: float = 200.0, gains: Gains = Gains(), sample: float = 0.02,
           start_values: dict | None = None) -> dict:
    """Runs the autopilot on fish.fmu until every waypoint is reached or
    ``t_max``; returns the log: arrays "time", "x", "y", "yaw", "speed",
    "tbf", "tail_offset", "yaw_set", "target", and "reached", the time
    each waypoint was reached (NaN if not)."""
    pilot = Autopilot(list(waypoints), speed=speed, radius=radius, gains=gains)
    n_sub = max(1, round(gains.period / sample))
    h = gains.period / n_sub
    log = {k: [] for k in ("time", "x", "y", "yaw", "speed", "tbf",
                           "tail_offset", "yaw_set", "target")}
    reached = [math.nan] * len(pilot.waypoints)
    # Samples of the last tail-beat period for the means.
    history: deque = deque()
    with FishFMU(fmu, instance_name="autopilot") as fish:
        tbf0 = gains.tbf_min if speed <= 0 else min(gains.tbf_max, speed / gains.stride)
        fish.start({**(start_values or {}), "tbf": tbf0, "tail_offset": 0.0})
        tbf, offset = tbf0, 0.0
        k = 0
        while fish.time < t_max - 1e-9 and not pilot.done():
            for j in range(n_sub):
                fish.time = k * gains.period + j * h
                fish.step(h)
                x, y, yaw = fish.get(["x", "y", "yaw"])
                history.append((fish.time, x, y, yaw))
            k += 1
            fish.time = k * gains.period
            # Keep one tail-beat period (at least one control period) of samples.
            window = 1.0 / max(tbf, 0.1)
            while len(history) > 2 and history[-1][0] - history[1][0] >= window:
                history.popleft()
            t0, x0, y0, yaw0 = history[0]
            t1, x1, y1, yaw1 = history[-1]
            span = t1 - t0
            yaws = np.unwrap([s[3] for s in history])
            yaw_mean = float(np.mean(yaws))
            r_mean = float((yaws[-1] - yaws[0]) / span) if span > 0 else 0.0
            u_mean = math.hypot(x1 - x0, y1 - y0) / span if span > 0 else 0.0
            before = pilot.target
            command = pilot.update(x1, y1, yaw_mean, r_mean, u_mean)
            for i in range(before, min(pilot.target, len(reached))):
                reached[i] = fish.time
            if not pilot.done():
                tbf, offset = command
                fish.set({"tbf": tbf, "tail_offset": offset})
                xw, yw = pilot.waypoints[pilot.target]
                yaw_set = math.atan2(yw - y1, xw - x1)
            else:
                yaw_set = math.nan
            for key, value in (("time", fish.time), ("x", x1), ("y", y1), ("yaw", yaw1),
                               ("speed", u_mean), ("tbf", tbf), ("tail_offset", offset),
                               ("yaw_set", yaw_set), ("target", pilot.target)):
                log[key].append(value)
    out = {k: np.asarray(v, dtype=float) for k, v in log.items()}
    out["reached"] = np.asarray(reached, dtype=float)
    out["waypoints"] = np.asarray(pilot.waypoints, dtype=float)
    return out


def closest_approach(log: dict) -> np.ndarray:
    """For each waypoint, the smallest distance of the logged path to it [m]."""
    return np.array([np.min(np.hypot(log["x"] - xw, log["y"] - yw))
                     for xw, yw in log["waypoints"]])


def plot(log: dict, path: Path, radius: float, speed: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(12, 7), layout="constrained")
    grid = fig.add_gridspec(3, 2, width_ratios=[1.1, 1])
    ax = fig.add_subplot(grid[:, 0])
    ax.plot(log["y"], log["x"], lw=1.2, label="path")
    start_xy = (0.0, 0.0)
    ax.plot(*start_xy, "go", label="start")
    for n, ((xw, yw), t) in enumerate(zip(log["waypoints"], log["reached"])):
        ax.add_patch(plt.Circle((yw, xw), radius, fill=False, ls="--", color="C3"))
        ax.plot(yw, xw, "C3x")
        label = f"{n + 1}: {t:.0f} s" if math.isfinite(t) else f"{n + 1}: missed"
        ax.annotate(label, (yw, xw), textcoords="offset points", xytext=(6, 6), fontsize=9)
    ax.set_xlabel("y (east) [m]")
    ax.set_ylabel("x (north) [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"waypoints (acceptance radius {radius:g} m)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")

    t = log["time"]
    deg = 180.0 / math.pi
    a1 = fig.add_subplot(grid[0, 1])
    a1.plot(t, deg * np.unwrap(log["yaw"]), lw=0.8, label="yaw")
    a1.plot(t, deg * np.unwrap(np.nan_to_num(log["yaw_set"])), "--", lw=0.8, label="yaw set")
    a1.set_ylabel("[deg]")
    a1.legend(loc="best")
    a1.grid(True, alpha=0.3)
    a2 = fig.add_subplot(grid[1, 1], sharex=a1)
    a2.plot(t, 100 * log["speed"], lw=0.8, label="speed (beat mean)")
    a2.axhline(100 * speed, color="k", ls="--", lw=0.8, label="set point")
    a2.set_ylabel("[cm/s]")
    a2.legend(loc="best")
    a2.grid(True, alpha=0.3)
    a3 = fig.add_subplot(grid[2, 1], sharex=a1)
    a3.plot(t, log["tbf"], lw=0.8, label="tbf [Hz]")
    a3.plot(t, deg * log["tail_offset"] / 10, lw=0.8, label="tail_offset [10 deg]")
    a3.set_xlabel("time [s]")
    a3.legend(loc="best")
    a3.grid(True, alpha=0.3)
    fig.suptitle("fish.fmu with a heading and speed autopilot")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m fishtools.autopilot",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", help="the FMU (default: $FISH_FMU, else target/fmu/fish.fmu)")
    parser.add_argument("--waypoints", nargs="+", metavar="X,Y",
                        help="waypoints [m], NED x (north), y (east); default: a 4-leg route")
    parser.add_argument("--speed", type=float, default=0.15, help="speed set point [m/s]")
    parser.add_argument("--radius", type=float, default=0.3, help="acceptance radius [m]")
    parser.add_argument("--t-max", type=float, default=200.0, help="give up after [s]")
    parser.add_argument("--out", default=str(REPO_ROOT / "target" / "fishtools"),
                        help="output folder (default: target/fishtools in the repository)")
    args = parser.parse_args(argv)
    waypoints = DEFAULT_WAYPOINTS
    if args.waypoints:
        waypoints = [tuple(float(c) for c in w.split(",")) for w in args.waypoints]
    log = follow(waypoints, args.fmu, speed=args.speed, radius=args.radius, t_max=args.t_max)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "autopilot.csv", "w", newline="") as f:
        keys = ["time", "x", "y", "yaw", "speed", "tbf", "tail_offset", "yaw_set", "target"]
        w = csv.writer(f)
        w.writerow(keys)
        w.writerows(zip(*(log[k] for k in keys)))
    plot(log, out / "autopilot.png", args.radius, args.speed)
    near = closest_approach(log)
    for n, ((xw, yw), t, d) in enumerate(zip(log["waypoints"], log["reached"], near)):
        when = f"reached at {t:.1f} s" if math.isfinite(t) else "missed"
        print(f"waypoint {n + 1} ({xw:g}, {yw:g}) m: {when}, closest {d:.2f} m")
    print(f"-> {out / 'autopilot.csv'}, {out / 'autopilot.png'}")
    return 0 if np.all(np.isfinite(log["reached"])) else 1


if __name__ == "__main__":
    sys.exit(main())
