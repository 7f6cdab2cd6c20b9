"""The operating-region sweep: the bell-shaped speed curve, and the same
numbers on a local dask.distributed cluster as in local processes."""

import csv

import numpy as np
import pytest

from fishtools import sweep

#: Looser than the CLI's defaults, to keep the suite quick: speeds settle to
#: 1 % (the bell's peak stands 10 % and more above its ends, see below).
SETTINGS = sweep.Settings(rtol=0.01, atol=2e-4, t_max=90.0)

#: TBF across the paper's range, bracketing the peaks the full sweep finds
#: at the defaults (1.9 Hz at 0.5 m, 2.3 Hz at 0.74 m, docs/MODEL.md,
#: section 13), two wavelengths.
TBF = (0.5, 1.5, 2.3, 2.8)
WAVELENGTHS = (0.5, 0.74)


@pytest.fixture(scope="module")
def local_rows(fmu_path):
    points = sweep.grid(TBF, WAVELENGTHS)
    rows = sweep.sweep(points, fmu_path, SETTINGS, workers=2, progress=False)
    return points, rows


def test_every_point_settles_and_swims(local_rows):
    points, rows = local_rows
    assert [(r["tbf"], r["wavelength"]) for r in rows] == \
        [(p.tbf, p.wavelength) for p in points]
    for r in rows:
        assert r["converged"] == 1, r
        assert np.isfinite([r["speed"], r["tail_amplitude"], r["electrical_power"]]).all()
        assert r["speed"] > 0.0


def test_speed_has_an_interior_maximum_per_wavelength(local_rows):
    # Physics notes, decision 4: with ideal kinematics speed would grow in
    # proportion to TBF; the servos' speed and torque limits make the
    # amplitude collapse above f_max = w_nl / (2 pi Theta) (1.1 to 2.4 Hz
    # for the joint amplitudes here at 6 V), so the curve peaks inside
    # 0.5 to 2.8 Hz. The peak stands clear of both ends (by 10 %), well
    # beyond the 1 % settling tolerance.
    _, rows = local_rows
    for (_, lam), (f, u) in sweep.curves(rows).items():
        k = int(np.argmax(u))
        assert 0 < k < len(f) - 1, (lam, f, u)
        assert u[k] > 1.1 * max(u[0], u[-1]), (lam, f, u)
        # The mechanism: well below the servo limit (0.5 Hz) the servos
        # follow the body wave, whose trailing-edge excursion is
        # 2 (c1 x + c2 x^2) = 15.15 cm at x = 0.30 m (physics notes), within
        # 20 % (two straight links and the servo lag, as in test_mission);
        # at 2.8 Hz they cannot and the excursion falls by more than 30 %.
        amp = {r["tbf"]: r["tail_amplitude"] for r in rows if r["wavelength"] == lam}
        assert amp[f[0]] == pytest.approx(0.1515, rel=0.2), (lam, amp)
        assert amp[f[-1]] < 0.7 * amp[f[0]], (lam, amp)


def test_dask_cluster_gives_the_local_result(fmu_path, local_rows):
    # Every run starts from fmi2Reset on its own instance, so where it runs
    # cannot matter: the rows are identical, bit for bit.
    from dask.distributed import LocalCluster

    points, rows = local_rows
    pick = [0, 3, 5, 6]  # a few points, both wavelengths, low and high TBF
    subset = [points[i] for i in pick]
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      host="127.0.0.1", dashboard_address=None) as cluster:
        remote = sweep.sweep(subset, fmu_path, SETTINGS, scheduler=cluster.scheduler_address,
                             progress=False)
    for i, r in zip(pick, remote):
        assert r == rows[i]


def test_serial_run_gives_the_parallel_result(fmu_path, local_rows):
    points, rows = local_rows
    again = sweep.sweep([points[2]], fmu_path, SETTINGS, workers=0, progress=False)
    assert again[0] == rows[2]


def test_outputs(local_rows, tmp_path):
    _, rows = local_rows
    sweep.write_csv(rows, tmp_path / "sweep.csv", body_length=0.74)
    with open(tmp_path / "sweep.csv") as f:
        back = list(csv.DictReader(f))
    assert len(back) == len(rows)
    assert float(back[3]["speed"]) == pytest.approx(rows[3]["speed"], rel=1e-12)
    assert float(back[3]["body_lengths_per_second"]) == pytest.approx(rows[3]["speed"] / 0.74)
    for name in ("fig5a.png", "heatmap.png"):
        plot = getattr(sweep, "plot_" + name.split(".")[0])
        plot(rows, tmp_path / name)
        assert (tmp_path / name).read_bytes()[:4] == b"\x89PNG"


def test_chunks_cover_every_point_once():
    points = sweep.grid(sweep.DEFAULT_TBF, sweep.DEFAULT_WAVELENGTHS, (5.0, 6.0))
    assert len(points) == 28 * 5 * 2
    chunks = sweep.chunks_of(points, 8)
    assert len(chunks) == 8
    indices = sorted(i for c in chunks for i, _ in c)
    assert indices == list(range(len(points)))
    assert max(map(len, chunks)) - min(map(len, chunks)) <= 1


def test_grid_helpers():
    assert sweep.frange(0.1, 2.8, 0.1) == list(sweep.DEFAULT_TBF)
    # No tail beats, no cycles to average over: refused before any FMU call.
    with pytest.raises(ValueError):
        sweep.steady_speed(None, sweep.Point(0.0, 0.74))


@pytest.mark.parametrize("integrator", ["rk4", "dopri5", "ros34pw2"])
def test_the_other_integrators_give_the_same_speeds(fmu_path, local_rows, integrator):
    # The command line's other integrators against the FMU's default (the
    # fixture): RK4 at 1 ms, the reference setting, DOPRI5 at 1e-6 and
    # ROS34PW2 at 3e-4. The default meets the accuracy budget's 1e-3 of the
    # cycle-mean speed (BENCHMARKS.md); asserted at these two points, which
    # are not near a stopping decision: the same stopping window and speeds
    # within 0.01 cm/s (the resolution of the sweep's peaks), far inside
    # the 1 % tolerance here.
    points, rows = local_rows
    settings = sweep.Settings(rtol=SETTINGS.rtol, atol=SETTINGS.atol, t_max=SETTINGS.t_max,
                              **sweep.INTEGRATORS[integrator])
    subset = [points[1], points[6]]
    adaptive = sweep.sweep(subset, fmu_path, settings, workers=0, progress=False)
    for p, a in zip(subset, adaptive):
        r = rows[points.index(p)]
        assert a["t_end"] == r["t_end"], (p, a["t_end"], r["t_end"])
        assert abs(a["speed"] - r["speed"]) < 1e-4, (p, a["speed"], r["speed"])
        assert a["speed"] != r["speed"]  # the other integrator did run


def test_the_command_line_refuses_a_tolerance_for_rk4(capsys):
    assert sweep.main(["--integrator", "rk4", "--integrator-tolerance", "1e-6"]) == 2
    assert "--integrator-tolerance" in capsys.readouterr().err
