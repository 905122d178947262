"""Batch work that outgrows one machine, on Dask (Debian python3-distributed).

    from dask.distributed import Client
    client = Client("tcp://scheduler:8786")          # or None: a local cluster
    df = wtim.batch.replay_logs(["drive1/", "drive2/"], "data/vehicle/rover4-hil-node.toml", client)
    mc = wtim.batch.mobility_monte_carlo(fit_result, n=200, client=client)

Each task is a process-level unit: it runs one of the project's programs
(wtim-node --replay, wtim-vehicle) in a scratch folder, and its input is a
small dict of paths and numbers, so that any worker with the same files and
programs can run it.  Re-running a task gives the same result.  A task that
fails is reported with its input (BatchFailed), never dropped.
"""
import contextlib
import json
import os
import pathlib
import subprocess
import tempfile
import tomllib

import numpy as np
import pandas as pd

from . import _paths, _wtim
from .jobs import set_path
from .model import Model

TASK_TIMEOUT_S = 3600.0  # one replay or one vehicle run; hours mean something hangs


class BatchFailed(RuntimeError):
    """Some tasks failed.  `failures` has one row per failed task (its input
    and the error); `results` holds what the other tasks returned."""

    def __init__(self, failures, results):
        self.failures = failures
        self.results = results
        first = failures.iloc[0]
        super().__init__(f"{len(failures)} tasks failed; first: {first['input']}: {first['error']}")


@contextlib.contextmanager
def _client(client, workers=None):
    """The caller's client, or a local cluster of worker processes for the call."""
    if client is not None:
        yield client
        return
    from dask.distributed import Client, LocalCluster
    n = workers or os.cpu_count() or 1
    with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as c:
        yield c


def _run(client, fn, inputs, workers=None):
    """Maps fn over inputs; (results in input order, failures as a DataFrame)."""
    with _client(client, workers) as c:
        futures = c.map(fn, inputs, pure=False)
        results, failures = [], []
        for task, future in zip(inputs, futures):
            try:
                results.append(future.result())
            except Exception as e:  # noqa: BLE001  (a task's own error, reported with its input)
                failures.append({"input": task, "error": f"{type(e).__name__}: {e}"})
    return results, pd.DataFrame(failures, columns=["input", "error"])


def _finish(frames, failures, inputs, on_failure):
    out = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
    out.attrs["inputs"] = inputs
    out.attrs["failures"] = failures
    if len(failures) and on_failure == "raise":
        raise BatchFailed(failures, out)
    return out


# ---------------------------------------------------------------- fleet logs

def _flag_names():
    from . import msg
    t = msg.soil_estimate_t
    return sorted(((getattr(t, k), k[len("QUALITY_"):].lower().replace("_", " "))
                   for k in dir(t) if k.startswith("QUALITY_")), key=lambda f: f[0])


def _flags_in_words(mask, names):
    words = [name for bit, name in names if int(mask) & bit]
    return ", ".join(words) if words else ""


def replay_one(task):
    """One recorded drive through `wtim-node --replay` (as fast as possible,
    LCM in memory): its --estimates-csv rows, with log, class_name and flags.
    Exit 5 (input skipped, counted on stderr) is a result; any other non-zero
    exit is an error carrying the node's stderr."""
    with tempfile.TemporaryDirectory(prefix="wtim-replay-") as d:
        csv = os.path.join(d, "estimates.csv")
        cmd = [task["node"], "--config", task["config"], "--replay", task["bus"], "--replay-speed", "0",
               "--lcm-url", "memq://", "--quiet", "--estimates-csv", csv]
        if task.get("lcm"):
            cmd += ["--replay-lcm", task["lcm"]]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=task.get("timeout_s", TASK_TIMEOUT_S))
        if p.returncode not in (0, 5):
            raise RuntimeError(f"wtim-node exited {p.returncode}: {p.stderr.strip()[-2000:]}")
        df = pd.read_csv(csv)
    df.insert(0, "log", task["log"])
    classes = {c["number"]: c["id"] for c in _wtim.soil_classes()}
    df["class_name"] = [classes.get(int(n), "unknown") for n in df["terrain_class_id"]]
    names = _flag_names()
    df["flags"] = [_flags_in_words(m, names) for m in df["quality_flags"]]
    df["replay_skipped_input"] = p.returncode == 5
    return df


def _log_task(log, config, node):
    """A drive as (bus log, LCM log): a folder with bus.log and inputs.lcmlog
    (as wtim-vehicle writes them), a (bus, lcm) pair, or a dict."""
    if isinstance(log, dict):
        bus, lcm, name = log["bus"], log.get("lcm"), log.get("name", log["bus"])
    elif isinstance(log, (tuple, list)):
        bus, lcm, name = log[0], log[1] if len(log) > 1 else None, log[0]
    else:
        folder = pathlib.Path(log)
        bus, name = folder / "bus.log", str(log)
        lcm = folder / "inputs.lcmlog" if (folder / "inputs.lcmlog").exists() else None
    return {"log": str(name), "bus": str(pathlib.Path(bus).resolve()),
            "lcm": str(pathlib.Path(lcm).resolve()) if lcm else None,
            "config": str(pathlib.Path(config).resolve()), "node": node}


def replay_logs(logs, config, client=None, on_failure="raise", workers=None):
    """Replays many recorded drives through the onboard estimator, one task
    each, with the results of `wtim-node --replay`.

    Returns one DataFrame: log, time_s, the --estimates-csv columns,
    class_name, flags (the quality flags in words), replay_skipped_input.
    With on_failure="raise" (the default) a failed task raises BatchFailed;
    with "report" the failures are in df.attrs["failures"]."""
    node = _paths.binary("wtim-node")
    inputs = [_log_task(log, config, node) for log in logs]
    frames, failures = _run(client, replay_one, inputs, workers)
    return _finish(frames, failures, inputs, on_failure)


# ------------------------------------------ mobility under soil uncertainty

def _absolute_soil_paths(spec, folder):
    """Every `soil = "file.toml"` of a vehicle spec, made absolute against its folder."""
    if isinstance(spec, dict):
        return {k: (str((folder / v).resolve()) if k == "soil" and isinstance(v, str) else
                    _absolute_soil_paths(v, folder)) for k, v in spec.items()}
    if isinstance(spec, list):
        return [_absolute_soil_paths(v, folder) for v in spec]
    return spec


def mobility_one(task):
    """One vehicle run with one soil: `wtim-vehicle` in a scratch folder, its
    summary.json's outcome beside the sampled soil values."""
    with tempfile.TemporaryDirectory(prefix="wtim-mobility-") as d:
        soil = os.path.join(d, "soil.toml")
        with open(soil, "w", encoding="utf-8") as f:
            f.write(_wtim.toml_dumps(task["soil_config"]))
        spec = dict(task["spec"])
        spec["vehicle"] = dict(spec["vehicle"], soil=soil)
        spec_path = os.path.join(d, "spec.toml")
        with open(spec_path, "w", encoding="utf-8") as f:
            f.write(_wtim.toml_dumps(spec))
        cmd = [task["vehicle"], "--scenario", task["scenario"], "--config", spec_path, "--duration",
               str(task["duration_s"]), "--out", os.path.join(d, "out"), "--no-plots"]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=task.get("timeout_s", TASK_TIMEOUT_S))
        if p.returncode != 0:
            raise RuntimeError(f"wtim-vehicle exited {p.returncode}: {p.stderr.strip()[-2000:]}")
        with open(os.path.join(d, "out", "summary.json"), encoding="utf-8") as f:
            summary = json.load(f)
    row = {"sample": task["sample"], **task["values"]}
    for key in ("stalled", "stall_slope_deg", "final_distance_m", "max_distance_m"):
        row[key] = summary[key]
    return pd.DataFrame([row])


def _soil_draws(soil, base, n, rng):
    """n {dotted soil path: value} draws that make a valid model of `base`."""
    if hasattr(soil, "params") and hasattr(soil, "cov"):  # a FitResult: its estimate and covariance
        paths = [p for p in soil.params.index if p.startswith("soil.")]
        if not paths:
            raise ValueError("mobility_monte_carlo: the fit has no free soil.* parameter to sample")
        mean = soil.params.value[paths].to_numpy()
        cov = soil.cov.loc[paths, paths].to_numpy()
        draw = lambda: dict(zip(paths, rng.multivariate_normal(mean, cov)))  # noqa: E731
    else:  # a soils.toml class id: each value from its spread
        classes = {c["id"]: c for c in _wtim.soil_classes()}
        if soil not in classes:
            raise ValueError(f"mobility_monte_carlo: soil = {soil!r} is neither a FitResult nor a soils.toml "
                             f"class ({', '.join(sorted(classes))})")
        spread = classes[soil]["values"]
        draw = lambda: {p: rng.normal(v, s) for p, (v, s) in spread.items()}  # noqa: E731
    draws = []
    for _ in range(100 * n):
        if len(draws) == n:
            return draws
        values = {p: float(x) for p, x in draw().items()}
        try:
            Model.from_dict(_with_paths(base.config, values))  # the model's own domain checks
        except ValueError:
            continue
        draws.append(values)
    raise ValueError(f"mobility_monte_carlo: only {len(draws)} of {n} draws lie in the parameters' domain")


def _with_paths(config, values):
    for path, value in values.items():
        set_path(config, path, value)
    return config


def mobility_monte_carlo(soil, n=100, scenario="rover4-slope", spec=None, duration_s=60.0, seed=1, client=None,
                         on_failure="raise", workers=None):
    """The distribution of a vehicle scenario's outcome under soil uncertainty
    (Gallina, Krenn and Schaefer, J. Terramechanics 2016).

    soil: a FitResult (its estimate and covariance; only soil.* parameters
    are sampled) or a data/soils.toml class id (each value from the class's
    spread).  The samples change the soil of the scenario's wheel config
    (spec: a vehicle TOML; default data/vehicle/<scenario>.toml).

    Returns one row per sample: sample, the sampled values (dotted paths,
    config units), stalled, stall_slope_deg, final_distance_m, max_distance_m."""
    spec_path = pathlib.Path(spec or _paths.data_file(f"vehicle/{scenario}.toml")).resolve()
    with open(spec_path, "rb") as f:
        spec_dict = _absolute_soil_paths(tomllib.load(f), spec_path.parent)
    base = Model.from_toml(spec_dict["vehicle"]["soil"])
    draws = _soil_draws(soil, base, int(n), np.random.default_rng(seed))
    vehicle = _paths.binary("wtim-vehicle")
    inputs = [{"sample": i, "values": v, "soil_config": _with_paths(base.config, v), "spec": spec_dict,
               "scenario": scenario, "duration_s": float(duration_s), "vehicle": vehicle}
              for i, v in enumerate(draws)]
    frames, failures = _run(client, mobility_one, inputs, workers)
    out = _finish(frames, failures, inputs, on_failure)
    out.attrs["inputs"] = [{k: t[k] for k in ("sample", "values")} for t in inputs]  # not the configs
    return out
