"""Benchmark (not a test): wtim.batch throughput with 1 and 2 Dask worker
processes on this machine, and the per-task overhead.  Goal (issue 18):
>= 1.7x with 2 workers on the 2-core machine.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_batch.py [--tasks 16] [--duration 30]

The tasks are mobility Monte Carlo runs (wtim-vehicle, rover4-slope, FJS-1
class spread) and fleet replays (wtim-node --replay of wtim-vehicle's
rover4-hil logs).  The overhead is the wall time per task of a task that
does nothing, through the same client.map path.
"""
import argparse
import pathlib
import subprocess
import tempfile
import time

from dask.distributed import Client, LocalCluster

import wtim.batch
from wtim import _paths

REPO = pathlib.Path(__file__).resolve().parents[2]


def nothing(x):
    return x


def timed(fn):
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--tasks", type=int, default=16)
    p.add_argument("--duration", type=float, default=30.0, help="simulated seconds per vehicle run")
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as d:
        drive = pathlib.Path(d) / "drive"
        subprocess.run([_paths.binary("wtim-vehicle"), "--scenario", "rover4-hil", "--duration", "20", "--out", drive,
                        "--no-plots"], check=True, capture_output=True)
        logs = [drive] * a.tasks
        config = REPO / "data" / "vehicle" / "rover4-hil-node.toml"
        rows = {}
        for workers in (1, 2):
            with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as c, \
                    Client(c) as client:
                client.gather(client.map(nothing, range(4 * workers)))  # warm the workers
                n = 200
                overhead = timed(lambda: client.gather(client.map(nothing, range(n), pure=False))) / n
                mob = timed(lambda: wtim.batch.mobility_monte_carlo("fjs1", n=a.tasks, duration_s=a.duration,
                                                                      seed=1, client=client))
                rep = timed(lambda: wtim.batch.replay_logs(logs, config, client))
                rows[workers] = (overhead, mob, rep)
                print(f"{workers} worker(s): overhead {1e3 * overhead:.2f} ms/task; mobility {a.tasks} runs "
                      f"{mob:.1f} s ({a.tasks / mob:.2f}/s); replay {a.tasks} logs {rep:.1f} s ({a.tasks / rep:.2f}/s)")
        print(f"speed-up with 2 workers: mobility {rows[1][1] / rows[2][1]:.2f}x, replay {rows[1][2] / rows[2][2]:.2f}x "
              "(goal >= 1.7x)")


if __name__ == "__main__":
    main()
