"""wtim.batch on a LocalCluster of 2 worker processes: fleet replays equal to
`wtim-node --replay` run by hand, vehicle Monte Carlo runs that repeat, and
failed tasks reported with their input."""
import pathlib
import shutil

import pandas as pd
import pytest

import wtim
import wtim.batch
from conftest import REPO, run, synthetic_run

NODE_CONFIG = REPO / "data" / "vehicle" / "rover4-hil-node.toml"


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c, \
            distributed.Client(c) as cl:
        yield cl


@pytest.fixture(scope="module")
def drives(bin_dir, tmp_path_factory):
    root = tmp_path_factory.mktemp("fleet")
    out = []
    for name, duration in (("short", "8"), ("long", "12")):
        code, _, err = run([bin_dir / "wtim-vehicle", "--scenario", "rover4-hil", "--duration", duration,
                            "--out", root / name, "--no-plots"])
        assert code == 0, err
        out.append(root / name)
    return out


def test_replay_logs_equals_the_node_run_by_hand(client, drives, bin_dir, tmp_path):
    df = wtim.batch.replay_logs(drives, NODE_CONFIG, client)
    assert list(df.columns[:2]) == ["log", "time_s"] and list(df.columns[-3:-1]) == ["class_name", "flags"]
    for d in drives:
        csv = tmp_path / f"{d.name}.csv"
        code, _, err = run([bin_dir / "wtim-node", "--config", NODE_CONFIG, "--replay", d / "bus.log", "--replay-lcm",
                            d / "inputs.lcmlog", "--replay-speed", "0", "--lcm-url", "memq://", "--quiet",
                            "--estimates-csv", csv])
        assert code == 0, err
        by_hand = pd.read_csv(csv)
        mine = df[df.log == str(d)].drop(columns=["log", "class_name", "flags", "replay_skipped_input"])
        pd.testing.assert_frame_equal(mine.reset_index(drop=True), by_hand)
    assert set(df.class_name) <= {c["id"] for c in wtim._wtim.soil_classes()} | {"unknown"}
    converged = df.quality_flags & wtim.msg.soil_estimate_t.QUALITY_CONVERGED != 0
    assert df["flags"][converged].str.contains("converged").all()  # df.flags is pandas' own attribute


def test_a_failed_replay_is_reported_with_its_input(client, drives, tmp_path):
    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "bus.log").write_text("")  # no frames: the node cannot replay it
    shutil.copy(drives[0] / "inputs.lcmlog", broken / "inputs.lcmlog")
    logs = [drives[0], tmp_path / "missing", broken]
    with pytest.raises(wtim.batch.BatchFailed) as e:
        wtim.batch.replay_logs(logs, NODE_CONFIG, client)
    failed = {f["log"] for f in e.value.failures["input"]}
    assert str(tmp_path / "missing") in failed
    assert set(e.value.results.log) <= {str(drives[0]), str(broken)}
    report = wtim.batch.replay_logs(logs, NODE_CONFIG, client, on_failure="report")
    assert len(report.attrs["failures"]) == len(e.value.failures)


def test_mobility_monte_carlo_repeats_and_samples_in_the_domain(client):
    a = wtim.batch.mobility_monte_carlo("fjs1", n=4, duration_s=45.0, seed=3, client=client)
    b = wtim.batch.mobility_monte_carlo("fjs1", n=4, duration_s=45.0, seed=3, client=client)
    pd.testing.assert_frame_equal(a, b)
    assert list(a["sample"]) == [0, 1, 2, 3]
    assert a.stalled.dtype == bool and (a.final_distance_m > 0).all()
    assert (a.max_distance_m >= a.final_distance_m - 1e-9).all()
    assert a.stall_slope_deg[a.stalled].between(0.0, 40.0).all() and a.stall_slope_deg[~a.stalled].isna().all()
    with pytest.raises(ValueError, match="neither a FitResult nor a soils.toml class"):
        wtim.batch.mobility_monte_carlo("no_such_soil", n=1, client=client)


def test_mobility_from_a_fit_samples_its_covariance(client, wheel_a):
    fitted = wtim.fit(synthetic_run(wheel_a, seed=2), wheel_a)
    mc = wtim.batch.mobility_monte_carlo(fitted, n=2, duration_s=20.0, seed=1, client=client)
    assert set(fitted.params.index) <= set(mc.columns)
    assert len(mc) == 2 and not mc.stalled.any()  # 20 s: the rover is still on gentle ground
