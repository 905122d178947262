"""wtim.Model: the model over numpy arrays, checked against the command line
(the same C++ through another front end) and against its own properties."""
import json
import math

import numpy as np
import pytest

import wtim
from conftest import WHEEL_A, run

REL_TOL = 1e-9  # two front ends of one C++ function: they agree to rounding


def test_solve_matches_wtim_eval(wheel_a, bin_dir):
    df = wheel_a.solve(load_N=[50.0, 80.0], slip=[0.1, 0.4], slip_angle_deg=[0.0, 5.0])
    for i, row in df.iterrows():
        code, out, err = run([bin_dir / "wtim", "eval", "--config", WHEEL_A, "--load", row.load_N, "--slip", row.slip,
                              "--slip-angle", row.slip_angle_deg])
        assert code == 0, err
        cli = json.loads(out)
        for field in wtim._wtim.RECORD_FIELDS:
            assert row[field] == pytest.approx(cli[field], rel=REL_TOL, abs=1e-12), field


def test_columns_are_inputs_then_record_then_status(wheel_a):
    df = wheel_a.solve(64.68, 0.2)
    fields = [f for f in wtim._wtim.RECORD_FIELDS if f != "slip"]
    assert list(df.columns) == ["load_N", "slip", "slip_angle_deg", *fields, "status", "message", "field", "value"]
    df = wheel_a.evaluate(0.01, 0.2)
    assert list(df.columns)[:3] == ["sinkage_m", "slip", "slip_angle_deg"]
    assert "sinkage_m" not in list(df.columns)[3:]


def test_solve_balances_the_load_and_evaluate_agrees(wheel_a):
    loads = np.linspace(30.0, 100.0, 8)
    solved = wheel_a.solve(loads, 0.3)
    assert (solved.status == "ok").all()
    np.testing.assert_allclose(solved.Fz_N, loads, rtol=1e-3)
    again = wheel_a.evaluate(solved.sinkage_m.to_numpy(), 0.3)
    np.testing.assert_allclose(again.Fx_N, solved.Fx_N, rtol=1e-9)


def test_scalars_broadcast_and_mismatched_lengths_are_named(wheel_a):
    assert len(wheel_a.solve([40.0, 50.0, 60.0], 0.2)) == 3
    with pytest.raises(ValueError, match="do not broadcast"):
        wheel_a.solve([40.0, 50.0], [0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="load_N: not numbers"):
        wheel_a.solve(["heavy"], 0.2)


def test_invalid_input_raises_naming_the_first_bad_index(wheel_a):
    loads = np.full(20, 50.0)
    loads[17] = -3.0
    loads[18] = np.nan
    with pytest.raises(ValueError, match=r"^load_N\[17\] = -3: must be finite and > 0$"):
        wheel_a.solve(loads, 0.2)
    with pytest.raises(ValueError, match=r"slip\[1\] = 1\.5"):
        wheel_a.solve(50.0, [0.2, 1.5])
    with pytest.raises(ValueError, match=r"sinkage_m\[0\]"):
        wheel_a.evaluate(np.inf, 0.2)


def test_a_model_outcome_is_a_row_status_with_its_reason(wheel_a):
    df = wheel_a.solve([50.0, 1e7], 0.2)
    assert df.status[0] == "ok" and df.message[0] is None
    assert df.status[1] != "ok"
    assert math.isnan(df.Fx_N[1])
    assert df.message[1] and df.field[1], "a NaN always comes with its reason"


def test_with_overrides_and_leaves_the_original(wheel_a):
    weaker = wheel_a.with_(soil={"cohesion": 10.0})
    assert weaker.config["soil"]["cohesion"] == 10.0
    assert wheel_a.config["soil"]["cohesion"] != 10.0
    a, b = wheel_a.solve(64.68, 0.3), weaker.solve(64.68, 0.3)
    assert b.Fx_N[0] < a.Fx_N[0]  # less cohesion, less drawbar pull


def test_dict_and_toml_round_trips(wheel_a, tmp_path):
    again = wtim.Model.from_dict(wheel_a.config)
    path = tmp_path / "wheel.toml"
    wheel_a.to_toml(path)
    reread = wtim.Model.from_toml(path)
    x = wheel_a.solve(64.68, 0.3).Fx_N[0]
    assert again.solve(64.68, 0.3).Fx_N[0] == x
    assert reread.solve(64.68, 0.3).Fx_N[0] == x


def test_bad_config_is_a_config_error_naming_the_key(wheel_a):
    with pytest.raises(wtim.ConfigError, match="soil.cohesion"):
        wheel_a.with_(soil={"cohesion": -1.0})
    with pytest.raises(wtim.ConfigError, match="soil.cohezion"):
        wheel_a.with_(soil={"cohezion": 1.0})
    with pytest.raises(ValueError):  # ConfigError is a ValueError
        wtim.Model.from_dict({"wheel": {"radius": "big"}})
    with pytest.raises(TypeError, match="soil.cohesion"):
        wheel_a.with_(soil={"cohesion": object()})
