"""The heading and speed autopilot meets its waypoints."""

import math

import numpy as np
import pytest

from fishtools import autopilot


@pytest.fixture(scope="module")
def log(fmu_path):
    return autopilot.follow(autopilot.DEFAULT_WAYPOINTS, fmu_path, speed=0.15, radius=0.3,
                            t_max=200.0)


def test_reaches_every_waypoint_in_time(log):
    # Distance: inside the 0.3 m (0.4 L) acceptance radius of each waypoint.
    near = autopilot.closest_approach(log)
    assert np.all(near <= 0.3), near
    # Time: the straight-line route length up to waypoint i at the 0.15 m/s
    # set point, plus 10 % for the arcs of the turns (the fish turns on a
    # radius of about 1 m: 0.15 m/s over a yaw rate of 0.1 to 0.2 rad/s at
    # full tail_offset), plus 10 s for the start from rest (surge time
    # constant about 7 s).
    legs = np.diff(np.vstack([[0.0, 0.0], log["waypoints"]]), axis=0)
    route = np.cumsum(np.hypot(legs[:, 0], legs[:, 1]))
    bound = 1.1 * route / 0.15 + 10.0
    assert np.all(np.isfinite(log["reached"])), log["reached"]
    assert np.all(log["reached"] <= bound), (log["reached"], bound)
    # In order, and not absurdly early either (the fish cannot beat its
    # best speed, 0.22 m/s at 6 V from the sweep, along the straight route).
    assert np.all(np.diff(log["reached"]) > 0)
    assert np.all(log["reached"] >= route / 0.22)


def test_holds_the_speed_set_point_on_the_straight(log):
    # On the first leg, after the start transient (15 s, two surge time
    # constants) and before the turn, the beat-averaged speed stays within
    # 10 % of the 0.15 m/s set point.
    t = log["time"]
    leg = (t > 15.0) & (t < log["reached"][0] - 2.0)
    assert leg.sum() > 20
    assert np.all(np.abs(log["speed"][leg] - 0.15) < 0.015)


def test_commands_stay_in_the_fmu_ranges(log):
    g = autopilot.Gains()
    assert np.all(np.abs(log["tail_offset"]) <= g.offset_max)
    assert np.all((log["tbf"] >= g.tbf_min) & (log["tbf"] <= g.tbf_max))


def test_heading_command_sign():
    # Positive tail_offset turns toward positive yaw (the FMU's convention),
    # so a waypoint to starboard (east, positive yaw from north) asks for a
    # positive offset, one to port for a negative one.
    for yw, sign in ((3.0, 1.0), (-3.0, -1.0)):
        p = autopilot.Autopilot([(0.0, yw)])
        tbf, offset = p.update(0.0, 0.0, 0.0, 0.0, 0.15)
        assert math.copysign(1.0, offset) == sign
        assert tbf == pytest.approx(0.15 / autopilot.Gains().stride)


def test_wrap():
    assert autopilot.wrap(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert autopilot.wrap(-3 * math.pi / 2) == pytest.approx(math.pi / 2)
    assert autopilot.wrap(0.25) == 0.25
