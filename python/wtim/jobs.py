"""wtim.fit, wtim.compare and wtim.diagnose: the `wtim fit`, `compare` and
`diagnose` commands on a pandas DataFrame, through the same C++ (wtim::api).
Their JSON is each result's `.json`; the tables are DataFrames."""
import contextlib
import json
import os
import tempfile

import numpy as np
import pandas as pd

from . import _wtim
from .model import Model

_DATA_NAME = "DataFrame"
_DEFAULT_FREE = ("c", "phi", "K")


class FitFailed(RuntimeError):
    """The fit is not a result: the solve failed, stopped at its start, or the
    data could not be fitted.  `report` is the whole JSON report, as `wtim fit`
    prints it with exit code 2."""

    def __init__(self, report, rejected=None):
        self.report = report
        self.rejected = rejected if rejected is not None else _rejected_frame([])
        why = report.get("error") or report.get("failure") or "the solve failed"
        super().__init__(f"fit failed: {why}")


def _csv_of(df):
    """The DataFrame as the measurement CSV every tool reads (line 1 = header,
    row i = line i + 2); NaN is an empty cell, a missing measurement."""
    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"expected a pandas.DataFrame of measurements, got {type(df).__name__}")
    return df.to_csv(index=False, float_format="%.17g", lineterminator="\n")


def _model_of(model):
    if isinstance(model, Model):
        return model
    if isinstance(model, dict):
        return Model.from_dict(model)
    return Model.from_toml(model)


def _rejected_frame(rows, index=None):
    """(line, reason) pairs as a DataFrame with the DataFrame's row label."""
    lines = [int(line) for line, _ in rows]
    frame = pd.DataFrame({"line": lines, "reason": [str(r) for _, r in rows]})
    if index is not None:
        frame.insert(1, "row", [index[line - 2] if 2 <= line < len(index) + 2 else None for line in lines])
    return frame


def _free_list(free):
    if isinstance(free, str):
        return free
    return ",".join(free)


def set_path(config, path, value):
    """config["a"]["b"][0] = value for the dotted path "a.b.0" of the parameter table."""
    *tables, last = path.split(".")
    node = config
    for key in tables:
        node = node.setdefault(key, {})
    if isinstance(node, list):
        node[int(last)] = value
    elif last.isdigit():  # an indexed coefficient whose array the config does not state
        raise ValueError(f"{path}: the config states no array '{'.'.join(tables)}' to write it into")
    else:
        node[last] = value


class FitResult:
    """A fit that is a result.  `.json` is `wtim fit`'s report."""

    def __init__(self, report, model, rejections, index):
        self.json = report
        self.model_in = model
        self.rejected = _rejected_frame(rejections, index)
        self.params = _param_frame(report["params"])
        std = self.params["std"].to_numpy()
        corr = np.asarray(report["correlation"], dtype=float)
        cov = corr * np.outer(std, std)
        #: the posterior covariance in config units (degrees for _deg keys), from std and correlation
        self.cov = pd.DataFrame(cov, index=self.params.index, columns=self.params.index)
        config = model.config
        for path, row in self.params.iterrows():
            set_path(config, path, float(row["value"]))
        #: the config with the fitted values, as every tool reads it
        self.model = Model.from_dict(config, source=f"{model.source} (fitted)")

    @property
    def converged(self):
        return bool(self.json["solver"]["converged"])

    def predict(self, df):
        """Per-row predictions of the fitted model against `df`, with residuals."""
        return predict(df, self.model)

    def sample_models(self, n, seed=None):
        """`n` models with the free parameters drawn from N(value, cov): for
        propagating the fit's uncertainty (sigma bands, Monte Carlo).  Draws
        outside a parameter's domain are redrawn (at most 100 times each)."""
        rng = np.random.default_rng(seed)
        mean, cov = self.params.value.to_numpy(), self.cov.to_numpy()
        models = []
        for _ in range(100 * n):
            if len(models) == n:
                break
            config = self.model.config
            for path, x in zip(self.params.index, rng.multivariate_normal(mean, cov)):
                set_path(config, path, float(x))
            try:
                models.append(Model.from_dict(config, source=f"{self.model.source} (draw)"))
            except ValueError:
                continue
        if len(models) < n:
            raise ValueError(f"sample_models: only {len(models)} of {n} draws lie in the parameters' domain")
        return models

    def to_toml(self, path):
        """Writes the fitted config, which every tool reads."""
        self.model.to_toml(path)

    def __getitem__(self, key):
        return self.json[key]

    def __repr__(self):
        return f"wtim.FitResult(\n{self.params}\n)"


def fit(df, model, free=_DEFAULT_FREE, start=None):
    """Fits the free parameters (c, phi, K or dotted config paths) to the
    measurements in `df` (the CSV's columns).  `start`: {name: value} in config
    units.  Raises FitFailed when the fit is not a result."""
    model = _model_of(model)
    csv = _csv_of(df)
    start_pairs = [(str(k), float(v)) for k, v in (start or {}).items()]
    text, failed, rejections = _wtim.fit(model.toml, model.source, csv, _DATA_NAME, _free_list(free), start_pairs)
    report = json.loads(text)
    rows = list(rejections)
    if failed:
        raise FitFailed(report, _rejected_frame(rows, df.index))
    return FitResult(report, model, rows, df.index)


class JointFitResult:
    """A joint fit over several datasets that is a result.  `.json` is
    `wtim fit --shared`'s report.  `.params`: the shared parameters (value,
    std, identifiable); `.own`: each dataset's own, indexed by (dataset,
    param), datasets counted from 0; `.agreement`: the test of whether the
    datasets agree on the shared parameters (`.agree`, its verdict in words)."""

    def __init__(self, report, rejected):
        self.json = report
        self.rejected = rejected
        self.params = _param_frame(report["params"])
        own = [(d, path, p) for d, ds in enumerate(report["datasets"]) for path, p in ds["params"].items()]
        index = pd.MultiIndex.from_tuples([(d, path) for d, path, _ in own], names=["dataset", "param"])
        self.own = _param_frame({i: p for i, (_, _, p) in enumerate(own)}).set_index(index)
        self.agreement = report["agreement"]

    @property
    def agree(self):
        return bool(self.agreement.get("agree", True))

    @property
    def converged(self):
        return bool(self.json["solver"]["converged"])

    def __getitem__(self, key):
        return self.json[key]

    def __repr__(self):
        return f"wtim.JointFitResult({self.agreement['verdict']}\n{self.params}\n)"


def _param_frame(params):
    """{name: {value, std, identifiable}} as a DataFrame indexed by name."""
    return pd.DataFrame(
        {
            "value": [p["value"] for p in params.values()],
            "std": [p["std"] for p in params.values()],
            "identifiable": [bool(p["identifiable"]) for p in params.values()],
        },
        index=pd.Index(list(params.keys()), name="param"),
    )


def fit_joint(datasets, shared, free=_DEFAULT_FREE, start=None):
    """One fit over several datasets, each a (DataFrame, model) pair, that
    share the parameters `shared` names ("soil.*", or a list of names): one
    soil for every wheel, the other free parameters each dataset's own, as
    `wtim fit --config A --data a.csv --config B --data b.csv --shared`.
    Raises FitFailed when the joint fit is not a result; `rejected` has a
    `dataset` column."""
    datasets = list(datasets)
    models = [_model_of(m) for _, m in datasets]
    csvs = [_csv_of(df) for df, _ in datasets]
    names = [f"{_DATA_NAME} {d}" for d in range(len(datasets))]
    start_pairs = [(str(k), float(v)) for k, v in (start or {}).items()]
    text, failed, rejections = _wtim.fit_joint([m.toml for m in models], [m.source for m in models], csvs, names,
                                               _free_list(free), _free_list(shared), start_pairs)
    report = json.loads(text)
    rows = list(rejections)
    frames = []
    for d, (df, _) in enumerate(datasets):  # each reason names its source ("DataFrame 1:12: ...")
        mine = [(line, reason) for line, reason in rows if str(reason).startswith(names[d] + ":")]
        frames.append(_rejected_frame(mine, df.index).assign(dataset=d))
    rejected = pd.concat(frames, ignore_index=True) if frames else _rejected_frame([])
    if failed:
        raise FitFailed(report, rejected)
    return JointFitResult(report, rejected)


def predict(df, model):
    """The model's prediction of every channel for the inputs in `df` (slip
    or the speeds, slip_angle_deg, load_N); measured columns, where present,
    get residuals.  The same as compare(df, model).rows."""
    return compare(df, model).rows


class Comparison:
    """The model at its config's parameters against measurements.  `.json` is
    `wtim compare --json`'s report; `.rows` one row per usable measurement."""

    def __init__(self, report, rows, rejected):
        self.json = report
        self.rows = rows
        self.rejected = rejected

    def __getitem__(self, key):
        return self.json[key]


def compare(df, model):
    model = _model_of(model)
    text, columns, rejected = _wtim.compare(model.toml, model.source, _csv_of(df), _DATA_NAME)
    rows = pd.DataFrame(columns)
    positions = rows["line"].to_numpy(dtype=int) - 2
    rows.insert(0, "row", df.index[positions] if len(positions) else [])
    for name in ("slip", "slip_angle_deg", "load_N"):
        if name in df.columns:
            rows.insert(rows.columns.get_loc("status"), name, df[name].to_numpy()[positions])
    if not text:
        raise ValueError(f"compare: no usable rows among {len(df)} ({len(rejected)} rejected)")
    return Comparison(json.loads(text), rows, _rejected_frame(rejected, df.index))


class Diagnosis:
    """The lab's diagnosis.  `.json` is `wtim diagnose`'s report
    (`recommended`, `candidates`, `after`, ...); `.report(dir)` writes
    report.json, residuals.csv and report.html."""

    def __init__(self, core, rejected):
        self._core = core
        self.json = json.loads(core.report_json())
        self.rejected = rejected

    @property
    def recommended(self):
        return self.json.get("recommended")

    def report(self, directory, python="/usr/bin/python3"):
        note = self._core.write_report(str(directory), python)
        return note or None

    def __getitem__(self, key):
        return self.json[key]


@contextlib.contextmanager
def _reference_file(reference):
    """The path of a reference fit's JSON: a FitResult's, written to a
    temporary file for the call, or the path given ("" for none)."""
    if reference is None:
        yield ""
    elif isinstance(reference, (FitResult, JointFitResult)):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "reference_fit.json")
            with open(path, "w") as f:
                json.dump(reference.json, f)
            yield path
    else:
        yield os.fspath(reference)


def diagnose(df, model, free=_DEFAULT_FREE, folds=5, seed=1, candidates=None, reference=None):
    """Fits the baseline, scores every candidate effect (or `candidates`) by
    cross-validation, and recommends one or none.  The valid candidate names
    are wtim.diagnose.candidates.  `reference`: a FitResult of another wheel
    on the same soil (wtim.fit), or the path of `wtim fit`'s JSON, whose soil
    and covariance are the prior (`wtim diagnose --reference`)."""
    model = _model_of(model)
    if isinstance(candidates, str):
        candidates = [c for c in candidates.split(",") if c]
    with _reference_file(reference) as reference_path:
        core = _wtim.diagnose(model.toml, model.source, _csv_of(df), _DATA_NAME, _free_list(free), int(folds),
                              int(seed), list(candidates or []), reference_path)
    rejected = _rejected_frame(core.rejections, df.index)
    if core.failed:
        raise FitFailed(json.loads(core.report_json()), rejected)
    return Diagnosis(core, rejected)


diagnose.candidates = [c.strip() for c in _wtim.CANDIDATES.split(",")]
