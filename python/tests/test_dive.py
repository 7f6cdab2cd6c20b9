"""Diving: the sink rate and the settling in depth obey buoyancy and the
head's heave drag (fishtools.analysis.heave_model)."""

import numpy as np
import pytest

from fishtools import analysis, dive


@pytest.fixture(scope="module")
def sink_and_coast(fmu_path):
    # At rest (no tail motion), 0.1 kg of ballast from 1 to 13 s, then 0.
    return dive.dive(fmu_path, ballast=0.1, t_on=1.0, hold=12.0, stop_time=40.0, rest=True)


def test_terminal_sink_rate(sink_and_coast):
    # k w_t^2 = m_b g with k = (1/2) rho Cd_c pi a b (head cross-flow drag
    # in pure heave; the tail has no heave drag): w_t = 20.45 cm/s at the
    # defaults. The approach is w_t tanh(t / tau), tau = M / (k w_t) = 1.7 s,
    # so after 12 s (7 tau) it is there to 1e-6; 0.5 % leaves room for the
    # slight pitch the offset CG takes and the 1-DOF idealization.
    log = sink_and_coast
    r = dive.report(log)
    assert r["terminal_measured"] == pytest.approx(r["terminal_predicted"], rel=5e-3)
    # And the depth grows at that rate: dz/dt = w at zero pitch and roll.
    t, z = log["time"], log["z"]
    late = (t > 10.0) & (t < 13.0)
    rate = np.polyfit(t[late], z[late], 1)[0]
    assert rate == pytest.approx(r["terminal_predicted"], rel=5e-3)


def test_neutral_coast_decays_as_one_over_t(sink_and_coast):
    # Ballast 0 again: M dw/dt = -k w^2, so 1/w grows linearly at k / M with
    # M = body + head added mass k2 rho V (Lamb). Fit 1/w over the coast:
    # slope within 2 % of k/M. The depth creeps on (logarithmically), but
    # heave dies out: |w| below a fifth of its release value by 40 s.
    log = sink_and_coast
    p = log["params"]
    h = analysis.heave_model(p, 0.0)
    t, w = log["time"], log["w"]
    coast = t > log["t_off"] + 0.5
    slope = np.polyfit(t[coast], 1.0 / w[coast], 1)[0]
    assert slope == pytest.approx(h.k / h.mass, rel=0.02)
    w0 = w[np.searchsorted(t, log["t_off"])]
    assert 0.0 < w[-1] < w0 / 5
    assert np.all(np.diff(w[coast]) < 0)  # monotone: no overshoot, no bounce


def test_depth_settles_where_the_heave_model_says(fmu_path):
    # With linear damping c = 2 N s/m the coast ends at
    # z_release + (M/k) ln(1 + k w_release / c); the time constant M / c is
    # 4 s, so 50 s after release |w| < 1e-4 m/s and the depth is there to 1 %
    # of the distance coasted.
    log = dive.dive(fmu_path, ballast=0.1, t_on=1.0, hold=9.0, stop_time=60.0, rest=True,
                    linear_damping=2.0)
    r = dive.report(log)
    assert r["terminal_measured"] == pytest.approx(r["terminal_predicted"], rel=5e-3)
    coasted = r["settled_depth_predicted"] - r["release_depth"]
    assert coasted > 0.2
    assert r["end_depth"] == pytest.approx(r["settled_depth_predicted"], abs=0.01 * coasted)
    assert abs(r["end_w_measured"]) < 1e-4
    # The last 10 s: the depth holds within 1 mm.
    late = log["time"] > 50.0
    assert np.ptp(log["z"][late]) < 1e-3


def test_the_fmu_agrees_with_the_heave_model_throughout(sink_and_coast):
    # The 6-DOF FMU against the 1-DOF heave ODE over the whole protocol:
    # heave velocity within 1 % of the terminal rate at every sample.
    log = sink_and_coast
    w_pred, z_pred = dive.heave_prediction(log)
    r = dive.report(log)
    assert np.max(np.abs(log["w"] - w_pred)) < 0.01 * r["terminal_predicted"]
