"""Swimming numbers from a simulated time series: whole-cycle averages,
Strouhal number, cost of transport, and the heave physics of a dive.

Pure numpy; nothing here touches the FMU, so every function is tested on
signals whose answer is known in closed form (python/tests/test_analysis.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def body_length(params: dict) -> float:
    """Body length L = head_length + the length of every tail link
    (``link1_length``, ``link2_length``, ... as many as the FMU has) [m]
    (0.44 + 0.15 + 0.15 = 0.74 m with fish.fmu's defaults, the seed paper's
    74 cm robot; 0.44 + 0.30 m with every fish<n>links.fmu's)."""
    links = [v for k, v in params.items()
             if k.startswith("link") and k.endswith("_length") and k[4:-7].isdigit()]
    if not links:
        raise KeyError("no link<j>_length among the parameters")
    return params["head_length"] + sum(links)


def cycle_window(t_end: float, tbf: float, n_cycles: int, t_start: float = 0.0):
    """The last ``n_cycles`` whole tail-beat cycles that end by ``t_end``:
    ``(t_a, t_b)`` with ``t_b = floor(f t_end) / f`` (the wave phase is
    integrated from 0 at ``t_start``, so cycles end at multiples of 1/f)
    and ``t_a = t_b - n/f``, ``t_a >= t_start``. Raises ValueError when
    fewer cycles fit."""
    if not (tbf > 0.0):
        raise ValueError(f"tbf = {tbf} Hz: no cycles to average over")
    period = 1.0 / tbf
    # A tolerance of 1e-9 cycles, so t_end = 30.0 at f = 1/3 Hz counts 10 cycles.
    k_end = math.floor((t_end - t_start) * tbf + 1e-9)
    if k_end < n_cycles:
        raise ValueError(
            f"only {k_end} whole cycles of {period:.3g} s fit in {t_end - t_start:g} s"
        )
    t_b = t_start + k_end * period
    return t_b - n_cycles * period, t_b


def time_mean(t: np.ndarray, y: np.ndarray, t_a: float, t_b: float) -> float:
    """Mean of the sampled signal ``y(t)`` over ``[t_a, t_b]``: the
    trapezoidal integral of its piecewise-linear interpolant over
    ``t_b - t_a``."""
    inside = (t > t_a) & (t < t_b)
    ts = np.concatenate(([t_a], t[inside], [t_b]))
    ys = np.concatenate(([np.interp(t_a, t, y)], y[inside], [np.interp(t_b, t, y)]))
    return float(np.trapezoid(ys, ts) / (t_b - t_a))


def progress_speed(t, x, y, t_a: float, t_b: float) -> float:
    """Average speed of progress over ``[t_a, t_b]``: the straight-line
    distance between the head's positions at the two times over the time
    [m/s]. Over whole cycles this removes the head's lateral recoil at the
    tail-beat frequency, which the instantaneous speed contains."""
    xa, xb = np.interp([t_a, t_b], t, x)
    ya, yb = np.interp([t_a, t_b], t, y)
    return float(math.hypot(xb - xa, yb - ya) / (t_b - t_a))


def peak_to_peak(t, y, t_a: float, t_b: float) -> float:
    """max - min of the samples of ``y`` in ``[t_a, t_b]``."""
    inside = (t >= t_a) & (t <= t_b)
    return float(np.ptp(y[inside]))


def excursion_across_path(x, y, direction=None) -> float:
    """Peak-to-peak excursion [m] of a point with earth-frame positions
    ``x``, ``y`` (samples over whole cycles, the first and the last one
    period apart in phase) across its mean path: the spread of its
    distances from the line through the samples' mean along the direction
    of progress: ``direction`` (a 2-vector, e.g. the head's displacement
    over the same whole cycles), by default the displacement from the
    first sample to the last (over whole cycles the periodic part of the
    motion cancels from it). For the
    trailing edge (``tail_tip_x``, ``tail_tip_y``) this is the amplitude A
    of the Strouhal number as fish data define it, in the earth frame,
    unlike ``tail_tip_lateral``, measured in the recoiling, yawing head's
    frame.

    Not the least-squares (principal-axis) line: over a few cycles a
    sideways oscillation correlates with the forward ramp (the integral of
    t sin(w t) over whole cycles is not zero), which tilts that line and
    inflates the excursion (0.139 m instead of 0.12 m for a 0.06 m sine
    over 4 cycles of 0.16 m/s, 1 Hz)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if direction is None:
        direction = (x[-1] - x[0], y[-1] - y[0])
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    normal = np.array([-d[1], d[0]])
    centred = np.column_stack([x - x.mean(), y - y.mean()])
    return float(np.ptp(centred @ normal))


def strouhal(tbf: float, amplitude: float, speed: float) -> float:
    """Strouhal number St = f A / U, A the peak-to-peak trailing-edge
    excursion in the earth frame (Triantafyllou et al. 1993; 0.2 to 0.4 for
    efficient cruising fish)."""
    return tbf * amplitude / speed


def cost_of_transport(power: float, mass: float, gravity: float, speed: float) -> float:
    """Dimensionless cost of transport COT = P / (m g U) (Gabrielli and
    von Karman 1950; Videler 1993)."""
    return power / (mass * gravity * speed)


@dataclass(frozen=True)
class Steady:
    """Steady swimming over whole cycles (see :func:`steady_swimming`)."""

    t_a: float
    t_b: float
    speed: float  #: speed of progress U [m/s]
    speed_drift: float  #: U over the last half of the window minus the first half [m/s]
    amplitude: float  #: peak-to-peak of tail_tip_lateral (head frame) [m]
    amplitude_earth: float  #: TE excursion across the path, earth frame, A [m]
    power: float  #: mean electrical power P [W]
    strouhal: float  #: f A / U, A in the earth frame
    cost_of_transport: float  #: P / (m g U)
    body_lengths_per_second: float  #: U / L


def steady_swimming(result: dict, tbf: float, mass: float, gravity: float,
                    length: float, n_cycles: int) -> Steady:
    """Swimming numbers over the last ``n_cycles`` whole cycles of a run.

    ``result`` maps "time", "x", "y", "tail_tip_lateral", "tail_tip_x",
    "tail_tip_y" and "electrical_power" to sampled arrays. ``speed_drift`` compares the
    first and second half of the window (whole cycles each when
    ``n_cycles`` is even): near zero when the run has reached its steady
    state.
    """
    t = np.asarray(result["time"], dtype=float)
    t_a, t_b = cycle_window(t[-1], tbf, n_cycles, t_start=t[0])
    x, y = np.asarray(result["x"]), np.asarray(result["y"])
    u = progress_speed(t, x, y, t_a, t_b)
    mid = 0.5 * (t_a + t_b)
    drift = progress_speed(t, x, y, mid, t_b) - progress_speed(t, x, y, t_a, mid)
    amp = peak_to_peak(t, np.asarray(result["tail_tip_lateral"]), t_a, t_b)
    inside = (t >= t_a) & (t <= t_b)
    # The direction of progress: the head's displacement over the whole
    # cycles of the window (its periodic recoil cancels).
    progress = (np.interp(t_b, t, x) - np.interp(t_a, t, x),
                np.interp(t_b, t, y) - np.interp(t_a, t, y))
    amp_earth = excursion_across_path(np.asarray(result["tail_tip_x"])[inside],
                                      np.asarray(result["tail_tip_y"])[inside],
                                      direction=progress)
    p = time_mean(t, np.asarray(result["electrical_power"]), t_a, t_b)
    return Steady(
        t_a=t_a,
        t_b=t_b,
        speed=u,
        speed_drift=drift,
        amplitude=amp,
        amplitude_earth=amp_earth,
        power=p,
        strouhal=strouhal(tbf, amp_earth, u),
        cost_of_transport=cost_of_transport(p, mass, gravity, u),
        body_lengths_per_second=u / length,
    )


# ---- heave: the physics of a dive -------------------------------------------

def neutral_head(params: dict) -> tuple[float, float, float]:
    """Semi-axes a, b [m] and displaced volume V [m3] of the head as the
    model sizes it: the tail links are neutrally buoyant and the head
    displaces its own mass of water,
    ``V = (body_mass - link1_mass - link2_mass) / rho``,
    ``a = head_length / 2``, ``(4/3) pi a b^2 = V``."""
    a = 0.5 * params["head_length"]
    head_mass = params["body_mass"] - params["link1_mass"] - params["link2_mass"]
    volume = head_mass / params["water_density"]
    b = math.sqrt(3.0 * volume / (4.0 * math.pi * a))
    return a, b, volume


def lamb_k2(a: float, b: float) -> float:
    """Lamb's added-mass factor k2 of a prolate spheroid for motion across
    its axis (Lamb, *Hydrodynamics*, 1932, sec. 373):
    ``e = sqrt(1 - b^2/a^2)``,
    ``beta0 = 1/e^2 - (1 - e^2)/(2 e^3) ln((1 + e)/(1 - e))``,
    ``k2 = beta0 / (2 - beta0)`` (0.8943 at a/b = 5)."""
    e = math.sqrt(1.0 - (b / a) ** 2)
    beta0 = 1.0 / e**2 - (1.0 - e**2) / (2.0 * e**3) * math.log((1.0 + e) / (1.0 - e))
    return beta0 / (2.0 - beta0)


@dataclass(frozen=True)
class Heave:
    """Heave of the resting fish: ``M dw/dt = W - B - c w - k |w| w``."""

    k: float  #: quadratic heave drag (1/2) rho Cd_c pi a b [kg/m]
    c: float  #: linear heave damping [N s/m] (the FMU's linear_damping)
    mass: float  #: body mass + ballast + added mass k2 rho V [kg]

    def terminal_velocity(self, net_weight: float) -> float:
        """The sink rate where drag balances the net weight W - B [N]:
        the positive root of ``k w^2 + c w = W - B`` [m/s] (for
        ``W - B > 0``)."""
        if self.k == 0.0:
            return net_weight / self.c
        return (-self.c + math.sqrt(self.c**2 + 4.0 * self.k * net_weight)) / (2.0 * self.k)

    def coast(self, w0: float, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Heave velocity w(t) and depth change z(t) - z(0) of a neutrally
        buoyant fish released at w0 > 0 (``M dw/dt = -c w - k w^2``):

        - c = 0: ``w = w0 / (1 + k w0 t / M)``,
          ``z = (M/k) ln(1 + k w0 t / M)``: w decays as 1/t and the depth
          grows without bound, logarithmically;
        - c > 0: ``w = c w0 e^(-c t/M) / (c + k w0 (1 - e^(-c t/M)))``,
          ``z = (M/k) ln(1 + (k w0 / c)(1 - e^(-c t/M)))``, which settles
          at ``(M/k) ln(1 + k w0 / c)``.
        """
        t = np.asarray(t, dtype=float)
        m, k, c = self.mass, self.k, self.c
        if c == 0.0:
            s = 1.0 + k * w0 * t / m
            return w0 / s, (m / k) * np.log(s)
        decay = np.exp(-c * t / m)
        w = c * w0 * decay / (c + k * w0 * (1.0 - decay))
        if k == 0.0:
            return w, (m * w0 / c) * (1.0 - decay)
        return w, (m / k) * np.log1p((k * w0 / c) * (1.0 - decay))

    def settled_depth_change(self, w0: float) -> float:
        """Where a release at w0 settles, ``(M/k) ln(1 + k w0 / c)`` [m]
        (``M w0 / c`` without quadratic drag; infinite when c = 0)."""
        if self.c == 0.0:
            return math.inf
        if self.k == 0.0:
            return self.mass * w0 / self.c
        return (self.mass / self.k) * math.log1p(self.k * w0 / self.c)


def heave_model(params: dict, ballast: float = 0.0) -> Heave:
    """The heave of the resting fish from the FMU's parameters.

    Heave drag is the head's strip-theory cross-flow drag, which for pure
    heave integrates to ``Z = -(1/2) rho Cd_c (pi a b) |w| w`` (pi a b is
    the spheroid's planform area; src/model/physics/drag.rs), plus the linear term
    ``-linear_damping w``. The tail's cross-flow drag acts only along the
    links' horizontal normals and its added mass likewise, so neither
    enters heave. The mass in heave is the whole body (head and links),
    the ballast, and the head's added mass ``k2 rho V`` (Lamb).
    """
    a, b, volume = neutral_head(params)
    rho = params["water_density"]
    k = 0.5 * rho * params["head_cross_flow_coefficient"] * math.pi * a * b
    mass = params["body_mass"] + ballast + lamb_k2(a, b) * rho * volume
    return Heave(k=k, c=params["linear_damping"], mass=mass)
