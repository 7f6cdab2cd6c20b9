"""The fish with n tail links, through fmpy: ``fish<n>links.fmu``, built by
``cargo run --release -p fmu -- --links n`` (here for linux64 only), for
n = 1, 3 and 4 beside fish.fmu's two links.

Each archive's table is generated for its n (build.rs, from
src/table/template.rs.in), so these tests check what the generation
gives: the variables of every joint and nothing more, a valid XML, and the
physics of the n-link tail seen from outside (rest, mirror symmetry,
Lighthill's thrust, the stride as n grows). The energy balance and the
pi-phase mirror of the free swimmer are checked on the same tails in Rust
(tests/physics_energy.rs, tests/physics_rest_symmetry.rs): they need the
mass matrix and the wave phase, which the FMU does not expose.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from fishtools.analysis import body_length
from fishtools.fmu import FishFMU
from fishtools.sweep import Point, Settings, steady_speed

LINKS = (1, 3, 4)

#: The per-joint variables of every table, {j} the joint's number.
PER_JOINT = ("theta{j}", "theta{j}_ref", "servo_torque{j}", "servo_current{j}",
             "link{j}_length", "link{j}_mass", "dtheta{j}", "der(theta{j})",
             "der(dtheta{j})")


@pytest.fixture(scope="module")
def archives(fmu_path, link_archive) -> dict:
    """{n: path} for n = 1, 3, 4, freshly built, and fish.fmu as n = 2."""
    built = {n: link_archive(n) for n in LINKS}
    built[2] = fmu_path
    return built


@pytest.mark.parametrize("n", LINKS)
def test_the_archive_validates_and_has_every_joints_variables(archives, n):
    path = archives[n]
    assert path.name == f"fish{n}links.fmu"
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    assert md.coSimulation.modelIdentifier == f"fish{n}links"
    assert md.modelExchange.modelIdentifier == f"fish{n}links"
    names = {v.name for v in md.modelVariables}
    for pattern in PER_JOINT:
        for j in range(1, n + 1):
            assert pattern.format(j=j) in names, pattern.format(j=j)
        assert pattern.format(j=n + 1) not in names
    # 6 + 6 body coordinates, an angle and a rate per joint, the phase.
    assert md.numberOfContinuousStates == 13 + 2 * n
    # The n links share the paper's 0.30 m tail and 0.25 kg equally.
    starts = {v.name: float(v.start) for v in md.modelVariables
              if v.start is not None and v.type == "Real"}
    for j in range(1, n + 1):
        assert starts[f"link{j}_length"] == pytest.approx(0.30 / n, rel=1e-15)
        assert starts[f"link{j}_mass"] == pytest.approx(0.25 / n, rel=1e-15)
    assert body_length(starts) == pytest.approx(0.74, rel=1e-15)
    # Two GUIDs from two tables.
    assert md.guid != read_model_description(str(archives[2])).guid


#: Body coordinates and joint angles that must stay zero at rest.
def rest_names(n: int) -> list[str]:
    return (["x", "y", "z", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r"]
            + [f"theta{j}" for j in range(1, n + 1)])


@pytest.mark.parametrize("n", LINKS)
def test_zero_amplitude_keeps_the_fish_at_rest(archives, n):
    # As for two links (tests/physics_rest_symmetry.rs): with W = B and zero
    # references the zero state is a fixed point of the ODE, so every body
    # coordinate and joint angle stays zero to rounding (1e-12) over 10 s;
    # the thrust too.
    names = rest_names(n) + ["thrust", "side_force"]
    with FishFMU(archives[n]) as fish:
        fish.start({"amplitude_scale": 0.0})
        worst = 0.0
        for _ in range(1000):
            fish.step(0.01)
            worst = max(worst, float(np.max(np.abs(fish.get(names)))))
    assert worst < 1e-12, worst


def mirror_run(path, offset: float, n: int) -> dict:
    """5 s from rest, the first joint's reference held at ``offset`` (no
    wave): the tail swings to the side, the head recoils and turns."""
    odd = ["y", "roll", "yaw", "v", "p", "r", "side_force", "yaw_moment",
           "tail_tip_lateral"] + [f"theta{j}" for j in range(1, n + 1)]
    even = ["x", "z", "pitch", "u", "w", "q", "thrust", "drag"]
    series = {name: [] for name in odd + even}
    with FishFMU(path) as fish:
        fish.start({"amplitude_scale": 0.0, "tail_offset": offset})
        for _ in range(500):
            fish.step(0.01)
            for name, v in zip(odd + even, fish.get(odd + even)):
                series[name].append(v)
    return {"odd": odd, "even": even,
            **{k: np.array(v) for k, v in series.items()}}


@pytest.mark.parametrize("n", LINKS)
def test_opposite_offsets_give_mirror_images(archives, n):
    # Reflection in the head's xz plane maps a solution with tail_offset d
    # to one with -d (y, roll, yaw and the lateral quantities change sign,
    # x, z, pitch and the thrust do not); the ODE's solution is unique, so
    # the two runs differ by rounding only: 1e-9 (m, rad, N) as for two
    # links.
    a = mirror_run(archives[n], 0.2, n)
    b = mirror_run(archives[n], -0.2, n)
    odd = max(float(np.max(np.abs(a[k] + b[k]))) for k in a["odd"])
    even = max(float(np.max(np.abs(a[k] - b[k]))) for k in a["even"])
    assert odd < 1e-9 and even < 1e-9, (odd, even)
    # Not trivially symmetric: the fish turns and its tail swings.
    assert np.max(np.abs(a["yaw"])) > 1e-3
    assert np.max(np.abs(a["side_force"])) > 0.1
    assert np.max(np.abs(a["theta1"])) > 0.1


@pytest.mark.parametrize("n", LINKS)
def test_clamped_thrust_matches_lighthills_closed_form(archives, n):
    # Lighthill (1960, 1970): in a flow tank (head clamped, flow U) the
    # small-amplitude mean thrust is T = (m/2) mean[(dh/dt)^2 - U^2
    # (dh/dx)^2] at the trailing edge, m = (pi/4) rho s^2 beta. With the head
    # clamped at zero yaw, h is tail_tip_lateral, and the last link of the
    # piecewise-straight tail has the slope tan(theta_1 + ... + theta_n).
    # dh/dt is the central difference of h on 400 samples per cycle (error
    # (omega dt)^2 / 6 = 4e-5 relative). The model's force is Lighthill's
    # large-amplitude one, so the two agree to the small-amplitude limit:
    # 2 % at amplitude 0.1, as for two links (tests/lighthill.rs).
    tbf, flow, per_cycle, cycles = 1.1, 0.173, 400, 4
    dt = 1.0 / tbf / per_cycle
    angles = [f"theta{j}" for j in range(1, n + 1)]
    with FishFMU(archives[n]) as fish:
        fish.start({"clamped": True, "ideal_servo": True, "flow_speed": flow,
                    "tbf": tbf, "amplitude_scale": 0.1})
        rho, s, beta = (fish.start_value(k) for k in
                        ("water_density", "fin_span", "added_mass_coefficient"))
        for _ in range(per_cycle):  # one settling cycle
            fish.step(dt)
        rows = []
        for _ in range(cycles * per_cycle + 2):
            fish.step(dt)
            rows.append(fish.get(["thrust", "tail_tip_lateral"] + angles))
    rows = np.array(rows)
    thrust, h, beta_te = rows[1:-1, 0], rows[:, 1], rows[1:-1, 2:].sum(axis=1)
    h_t = (h[2:] - h[:-2]) / (2.0 * dt)
    m = math.pi / 4.0 * rho * s * s * beta
    expected = m / 2.0 * np.mean(h_t ** 2 - flow ** 2 * np.tan(beta_te) ** 2)
    mean_thrust = float(np.mean(thrust))
    assert expected > 0.0
    assert abs(mean_thrust - expected) < 0.02 * expected, (mean_thrust, expected)


def observed_order(a: float, b: float, c: float, strides: dict) -> float:
    """The order q of an error C / n^q from the strides at a < b < c: the
    root of (a^-q - b^-q) / (b^-q - c^-q) = (S_b - S_a) / (S_c - S_b) (the
    ratio grows with q), by bisection on 0.1 to 10."""
    want = (strides[b] - strides[a]) / (strides[c] - strides[b])
    lo, hi = 0.1, 10.0
    for _ in range(100):
        q = 0.5 * (lo + hi)
        if (a ** -q - b ** -q) / (b ** -q - c ** -q) < want:
            lo = q
        else:
            hi = q
    return 0.5 * (lo + hi)


def test_the_ideal_servo_stride_converges_as_links_are_added(archives):
    # With ideal servos every joint lies on the body wave h = A(x) sin(kx -
    # omega t) (the joint references' rule), so the n-link tail is the
    # wave's inscribed polygon and becomes the continuous carangiform body
    # as n grows; the stride U / f converges with it, to the continuous
    # wave's. The chords leave the curve by O((L/n)^2), which dominates at
    # small n (the last chord's slope misses the wave's tangent at the
    # trailing edge by O(L/n), a term with a small coefficient that takes
    # over past n = 12; examples/tail_links.rs to n = 32: the stride tends
    # to 0.1525 m, docs/MODEL.md section 13, "The number of tail links").
    # Checked on fish1links, fish.fmu (its links' masses made equal like
    # the others'), fish3links and fish4links: the stride grows with n,
    # each gain is at most half the one before, and the order of
    # convergence observed on n = 2, 3, 4 is that of the chord error, 2
    # (1.5 to 2.5; 1.76 measured).
    strides = {}
    for n in (1, 2, 3, 4):
        params = {"ideal_servo": 1.0}
        if n == 2:
            params.update(link1_mass=0.125, link2_mass=0.125)
        with FishFMU(archives[n]) as fish:
            row = steady_speed(fish, Point(1.0, 0.74, 6.0, tuple(params.items())),
                               Settings(rtol=2e-4, atol=1e-6))
        assert row["converged"] == 1, (n, row)
        strides[n] = row["speed"] / 1.0
    gains = [strides[n + 1] - strides[n] for n in (1, 2, 3)]
    assert all(g > 0.0 for g in gains), strides
    assert gains[1] < 0.5 * gains[0] and gains[2] < 0.5 * gains[1], gains
    q = observed_order(2, 3, 4, strides)
    assert 1.5 < q < 2.5, (q, strides)


@pytest.mark.parametrize("n", LINKS)
def test_the_animation_draws_every_link_of_the_archive(archives, n, tmp_path):
    # fishtools.animate reads the joints and links from the archive's
    # table: n links drawn, the drawn trailing edge (from the n joint
    # angles and link lengths alone) the FMU's tail_tip_lateral to
    # rounding, and the files with their frames (1 s at 5 frames per
    # second, both ends included: 6).
    from PIL import Image

    from fishtools import animate

    swim = animate.simulate(archives[n], stop_time=3.0)
    assert swim.n_links == n and swim.tail_n.shape[1] == n + 1
    assert np.abs(swim.tail_b[:, -1, 1] - swim.tail_tip_lateral).max() < 1e-12
    assert np.ptp(swim.tail_tip_lateral[swim.t > 2.0]) > 0.03
    written = animate.write_all(swim, tmp_path, duration=1.0, fps=5.0)
    assert tmp_path / "swim.gif" in written and tmp_path / "cycle.png" in written
    with Image.open(tmp_path / "swim.gif") as im:
        assert im.n_frames == 6
    with Image.open(tmp_path / "cycle.png") as im:
        assert im.format == "PNG"
