"""Benchmark (not a test): is the onboard estimator's sigma calibrated on the
MuJoCo rover (issue 16, item 3: "the MuJoCo rover replay at 50 seeds in two
cells")?  Each seed drives rover4-hil for 60 s (wtim-vehicle, its noise drawn
from the seed) and replays the logs through wtim-node; the last estimate's
error in units of its own sigma, z, should then be N(0, 1) over the seeds:
1 sigma coverage 68 %, 2 sigma 95 %.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_rover_calibration.py \
        --seeds 1:50 --cell plant [--out DIR] [--workers 2]

Cells: `plant` (the rover's noise levels of data/vehicle/rover4-hil.toml) and
`ground_speed_x3` (3 mm/s on every ground-speed component instead of 1).
Resumable: each seed's row is appended to DIR/<cell>.csv, and seeds already
there are not run again.  The table is printed from everything in the file.
Takes about 10 s of CPU per seed (the plant steps at 0.25 ms since 24 December).
"""
import argparse
import math
import os
import pathlib
import re
import subprocess
import tempfile

import pandas as pd

import wtim.batch
from wtim import _paths

REPO = pathlib.Path(__file__).resolve().parents[2]
SPEC = REPO / "data" / "vehicle" / "rover4-hil.toml"
NODE_CONFIG = REPO / "data" / "vehicle" / "rover4-hil-node.toml"
DURATION_S = 60.0
EPOCH_S = 1.7e9                     # rover4-hil.toml [hil] epoch_s
TRUTH = {"c": 800.0, "phi": 37.2, "K": 0.020}  # data/paper/table4_fjs1_wheel_a.toml
COLUMNS = {"c": ("cohesion_Pa", "cohesion_std_Pa"), "phi": ("friction_angle_deg", "friction_angle_std_deg"),
           "K": ("shear_modulus_m", "shear_modulus_std_m")}
CELLS = {"plant": {}, "ground_speed_x3": {"ground_speed_noise_m_s": "0.003"}}


def vehicle_spec(seed, cell):
    """rover4-hil.toml with this seed and cell, its soil path made absolute."""
    text = SPEC.read_text()
    text = re.sub(r"^soil = \"([^\"]+)\"", lambda m: f'soil = "{(SPEC.parent / m.group(1)).resolve()}"', text,
                  flags=re.M)
    text = re.sub(r"^seed = \d+", f"seed = {seed}", text, flags=re.M)
    for key, value in CELLS[cell].items():
        text, n = re.subn(rf"^{key} = [^\s#]+", f"{key} = {value}", text, flags=re.M)
        assert n == 1, key
    return text


def one_seed(task):
    seed, cell = task["seed"], task["cell"]
    with tempfile.TemporaryDirectory(prefix="wtim-rover-cal-") as d:
        spec = pathlib.Path(d) / "rover.toml"
        spec.write_text(vehicle_spec(seed, cell))
        out = pathlib.Path(d) / "out"
        subprocess.run([task["vehicle"], "--scenario", "rover4-hil", "--config", str(spec), "--duration",
                        str(DURATION_S), "--out", str(out), "--no-plots"], check=True, capture_output=True)
        df = wtim.batch.replay_one({"log": str(seed), "bus": str(out / "bus.log"), "lcm": str(out / "inputs.lcmlog"),
                                    "config": str(NODE_CONFIG), "node": task["node"]})
    last = df.iloc[-1]
    row = {"seed": seed, "cell": cell, "estimates": len(df),
           "converged_from_20s": float(((df.quality_flags & 1) != 0)[df.time_s - EPOCH_S >= 20.0].mean())}
    for p, (value, std) in COLUMNS.items():
        row[p], row[f"std_{p}"] = last[value], last[std]
        row[f"z_{p}"] = (last[value] - TRUTH[p]) / last[std] if last[std] > 0 else math.nan
    return row


def binomial_interval(n, p, z=3.29):
    """Normal approximation of the 99.9 % interval of a coverage share at n seeds."""
    half = z * math.sqrt(p * (1 - p) / n)
    return p - half, p + half


def report(rows):
    print("| cell | seeds | c 1σ/2σ % | φ 1σ/2σ % | K 1σ/2σ % | RMS z (c, φ, K) | mean z (c, φ, K) | converged from 20 s |")
    print("|---|---|---|---|---|---|---|---|")
    for cell, g in rows.groupby("cell"):
        n = len(g)
        lo1, hi1 = binomial_interval(n, 0.683)
        lo2, hi2 = binomial_interval(n, 0.954)
        cov = []
        for p in COLUMNS:
            z = g[f"z_{p}"].abs()
            c1, c2 = (z <= 1).mean(), (z <= 2).mean()
            mark = "" if lo1 <= c1 <= hi1 and lo2 <= c2 <= min(hi2, 1.0) else " ✗"
            cov.append(f"{100 * c1:.0f}/{100 * c2:.0f}{mark}")
        rms = ", ".join(f"{math.sqrt((g[f'z_{p}'] ** 2).mean()):.2f}" for p in COLUMNS)
        mean = ", ".join(f"{g[f'z_{p}'].mean():+.2f}" for p in COLUMNS)
        print(f"| {cell} | {n} | {' | '.join(cov)} | {rms} | {mean} | {100 * g.converged_from_20s.mean():.0f} % |")
    print(f"\n✗: outside the 99.9 % binomial interval of 68.3 % / 95.4 % at that many seeds.")
    # A sigma that covers too much or too little: the seeds' own scatter against the mean reported sigma.
    if all(p in rows for p in COLUMNS):
        for cell, g in rows.groupby("cell"):
            ratio = ", ".join(f"{p} {g[p].std() / g[f'std_{p}'].mean():.2f}" for p in COLUMNS)
            print(f"{cell}: scatter of the last estimate over the seeds / mean sigma: {ratio}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seeds", default="1:50", help="A:B, inclusive")
    p.add_argument("--cell", choices=sorted(CELLS), default="plant")
    p.add_argument("--out", default="out/bench_rover_calibration")
    p.add_argument("--workers", type=int, default=os.cpu_count())
    a = p.parse_args()
    first, last = (int(x) for x in a.seeds.split(":"))
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    csv = out / f"{a.cell}.csv"
    done = set(pd.read_csv(csv).seed) if csv.exists() else set()
    tasks = [{"seed": s, "cell": a.cell, "vehicle": _paths.binary("wtim-vehicle"), "node": _paths.binary("wtim-node")}
             for s in range(first, last + 1) if s not in done]
    if tasks:
        from dask.distributed import Client, LocalCluster
        with LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
                Client(cl) as client:
            for future in client.map(one_seed, tasks, pure=False):
                row = pd.DataFrame([future.result()])
                row.to_csv(csv, mode="a", header=not csv.exists(), index=False)
    report(pd.read_csv(csv))


if __name__ == "__main__":
    main()
