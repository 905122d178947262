"""wtim.fit and FitResult: the same fit as `wtim fit`, its parameters and
covariance as tables, predictions, and the fitted config written back."""
import json

import numpy as np
import pandas as pd
import pytest

import wtim
from conftest import WHEEL_A, run, synthetic_run

TRUTH = {"soil.cohesion": 1800.0, "soil.friction_angle_deg": 35.0, "soil.shear_modulus": 0.012}
Z_MAX = 4.0  # |value - truth| / std beyond which a calibrated sigma (p < 1e-4) is wrong


@pytest.fixture(scope="module")
def truth_model(wheel_a):
    return wheel_a.with_(soil={"cohesion": 1800.0, "friction_angle_deg": 35.0, "shear_modulus": 0.012})


@pytest.fixture(scope="module")
def run1(truth_model):
    return synthetic_run(truth_model, seed=1)


@pytest.fixture(scope="module")
def result(run1, wheel_a):
    return wtim.fit(run1, wheel_a, start={"c": 1000.0, "phi": 30.0, "K": 0.01})


def test_fit_finds_the_truth_within_its_sigma(result):
    assert result.converged
    assert list(result.params.index) == list(TRUTH)
    for path, truth in TRUTH.items():
        z = (result.params.value[path] - truth) / result.params["std"][path]
        assert abs(z) < Z_MAX, (path, result.params.loc[path].to_dict())
    assert result.params.identifiable.dtype == bool


def test_covariance_is_symmetric_positive_definite_in_config_units(result):
    cov = result.cov.to_numpy()
    np.testing.assert_allclose(cov, cov.T, rtol=1e-12)
    assert np.all(np.linalg.eigvalsh(cov) > 0)
    np.testing.assert_allclose(np.sqrt(np.diag(cov)), result.params["std"], rtol=1e-12)


def test_same_numbers_as_the_command_line(result, run1, bin_dir, tmp_path):
    csv = tmp_path / "run.csv"
    run1.to_csv(csv, index=False, float_format="%.17g")
    code, out, err = run([bin_dir / "wtim", "fit", "--config", WHEEL_A, "--data", csv, "--quiet",
                          "--start", "c=1000,phi=30,K=0.01"])
    assert code == 0, err
    cli = json.loads(out)
    for path, p in cli["params"].items():
        assert result.params.value[path] == pytest.approx(p["value"], rel=1e-9)
        assert result.params["std"][path] == pytest.approx(p["std"], rel=1e-9)


def test_predict_gives_residuals_of_the_fitted_model(result, run1):
    pred = result.predict(run1)
    assert len(pred) == len(run1)
    assert (pred.status == "ok").all()
    np.testing.assert_allclose(pred.residual_drawbar_N, pred.measured_drawbar_N - pred.predicted_drawbar_N,
                               atol=1e-9)
    z = pred.residual_drawbar_N / pred.sigma_drawbar_N
    assert 0.5 < np.sqrt(np.mean(z ** 2)) < 1.5  # the fitted model is at the noise


def test_to_toml_writes_a_config_every_tool_reads(result, tmp_path, bin_dir):
    path = tmp_path / "fitted.toml"
    result.to_toml(path)
    fitted = wtim.Model.from_toml(path)
    assert fitted.config["soil"]["cohesion"] == pytest.approx(result.params.value["soil.cohesion"], rel=1e-15)
    code, out, err = run([bin_dir / "wtim", "eval", "--config", path, "--load", 64.68, "--slip", 0.3])
    assert code == 0, err
    assert json.loads(out)["Fx_N"] == pytest.approx(fitted.solve(64.68, 0.3).Fx_N[0], rel=1e-9)


def test_bad_rows_are_rejected_with_their_row_and_reason(run1, wheel_a):
    bad = run1.copy()
    bad.index = [f"r{i}" for i in range(len(bad))]
    bad.loc["r5", "load_N"] = -3.0
    r = wtim.fit(bad, wheel_a, start={"c": 1000.0, "phi": 30.0, "K": 0.01})
    assert len(r.rejected) == 1
    assert r.rejected.row[0] == "r5" and r.rejected.line[0] == 7
    assert "load_N" in r.rejected.reason[0] and "-3" in r.rejected.reason[0]


def test_a_fit_that_is_not_a_result_raises_fit_failed(run1, wheel_a):
    with pytest.raises(wtim.FitFailed) as e:
        wtim.fit(run1.iloc[:2], wheel_a)  # 2 rows cannot fix 3 parameters
    assert "error" in e.value.report
    with pytest.raises(ValueError, match="^start: unknown parameter 'x'"):
        wtim.fit(run1, wheel_a, start={"x": 1.0})
    with pytest.raises(ValueError, match="^free: "):
        wtim.fit(run1, wheel_a, free=["c", "c"])
    with pytest.raises(TypeError, match="DataFrame"):
        wtim.fit(run1.to_dict(), wheel_a)


def test_compare_and_diagnose_carry_the_json(run1, wheel_a, truth_model):
    c = wtim.compare(run1, truth_model)
    assert c["evaluated"] == len(run1)
    assert c.rows.row.tolist() == list(run1.index)
    d = wtim.diagnose(run1, wheel_a, candidates=["wong_shear"], folds=3)
    assert {"baseline", "candidates", "recommended", "after"} <= set(d.json)
    assert d.recommended is None  # no effect is hidden in these data
    with pytest.raises(ValueError, match="candidates: unknown effect 'nope'; the candidates are grousers"):
        wtim.diagnose(run1, wheel_a, candidates=["nope"])
    assert "trench_bulldozing" in wtim.diagnose.candidates


def test_diagnosis_report_folder(run1, wheel_a, tmp_path):
    d = wtim.diagnose(run1, wheel_a, candidates=["wong_shear"], folds=3)
    d.report(tmp_path / "lab")
    assert json.loads((tmp_path / "lab" / "report.json").read_text())["samples"] == d["samples"]
    residuals = pd.read_csv(tmp_path / "lab" / "residuals.csv")
    assert len(residuals) == len(run1)


def test_diagnose_takes_a_reference_fit_as_the_soil_prior(run1, wheel_a, tmp_path):
    # A FitResult or the path of its JSON: the same prior (wtim diagnose --reference).
    ref = wtim.fit(run1, wheel_a)
    by_result = wtim.diagnose(run1, wheel_a, candidates=["wong_shear"], folds=3, reference=ref)
    assert any("reference fit" in n for n in by_result["notes"])
    path = tmp_path / "ref.json"
    path.write_text(json.dumps(ref.json))
    by_path = wtim.diagnose(run1, wheel_a, candidates=["wong_shear"], folds=3, reference=path)
    assert by_path["baseline"]["fit"]["free_std"] == by_result["baseline"]["fit"]["free_std"]
    for name, sd in by_path["baseline"]["fit"]["free_std"].items():
        assert sd < ref.params.loc[name, "std"], name  # the same data twice: narrower
    with pytest.raises(ValueError, match="--reference"):
        wtim.diagnose(run1, wheel_a, candidates=["wong_shear"], folds=3, reference=tmp_path / "missing.json")


# Issue 15, item 3: one soil for two wheels (the paper's wheel A, and a
# narrower, larger wheel on the same soil), as `wtim fit --shared`.
@pytest.fixture(scope="module")
def wheel_b(truth_model):
    return truth_model.with_(wheel={"radius": 0.12, "width": 0.08})


def test_fit_joint_shares_the_soil_and_agrees_with_the_command_line(truth_model, wheel_a, wheel_b, run1, bin_dir,
                                                                   tmp_path):
    run_b = synthetic_run(wheel_b, seed=2)
    start = {"c": 1000.0, "phi": 30.0, "K": 0.01}
    joint = wtim.fit_joint([(run1, wheel_a), (run_b, wheel_b)], shared="soil.*", start=start)
    assert joint.converged and joint.agree, joint.agreement
    assert list(joint.params.index) == list(TRUTH)
    assert joint.own.empty  # every free parameter is shared
    alone = wtim.fit(run1, wheel_a, start=start)
    for path, truth in TRUTH.items():
        assert abs(joint.params.value[path] - truth) < Z_MAX * joint.params["std"][path], path
        assert joint.params["std"][path] < alone.params["std"][path], path  # two wheels know more
    # The same numbers as the command line.
    a_csv, b_csv, b_toml = tmp_path / "a.csv", tmp_path / "b.csv", tmp_path / "b.toml"
    run1.to_csv(a_csv, index=False, float_format="%.17g")
    run_b.to_csv(b_csv, index=False, float_format="%.17g")
    wheel_b.to_toml(b_toml)
    code, out, err = run([bin_dir / "wtim", "fit", "--config", WHEEL_A, "--data", a_csv, "--config", b_toml,
                          "--data", b_csv, "--shared", "soil.*", "--quiet", "--start", "c=1000,phi=30,K=0.01"])
    assert code == 0, err
    cli = json.loads(out)
    for path, p in cli["params"].items():
        assert joint.params.value[path] == pytest.approx(p["value"], rel=1e-9)


def test_fit_joint_with_an_own_parameter_and_bad_input(wheel_a, wheel_b, run1):
    run_b = synthetic_run(wheel_b, seed=3)
    joint = wtim.fit_joint([(run1, wheel_a), (run_b, wheel_b)], shared=["c", "phi"])
    assert list(joint.own.index) == [(0, "soil.shear_modulus"), (1, "soil.shear_modulus")]
    with pytest.raises(ValueError, match="names none of the free parameters"):
        wtim.fit_joint([(run1, wheel_a), (run_b, wheel_b)], shared="wheel.*")
    with pytest.raises(wtim.FitFailed, match="dataset 2"):
        wtim.fit_joint([(run1, wheel_a), (run_b.iloc[:2], wheel_b)], shared="soil.*")


def test_a_joint_fit_is_a_reference_for_diagnose(wheel_a, wheel_b, run1):
    joint = wtim.fit_joint([(run1, wheel_a), (synthetic_run(wheel_b, seed=4), wheel_b)], shared="soil.*")
    d = wtim.diagnose(run1, wheel_a, folds=2, candidates=["sidewalls"], reference=joint)
    assert any("reference fit" in n for n in d.json["notes"]), d.json["notes"]
