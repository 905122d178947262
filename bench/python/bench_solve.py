"""Benchmark (not a test): Model.solve over 10^5 rows, numpy in and a pandas
DataFrame out, against the bare C++ loop of solve_equilibrium over the same
rows inside the extension.  Goal (issue 18): within 1.5x.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_solve.py [--rows 100000] [--repeats 5]
"""
import argparse
import pathlib
import time

import numpy as np

import wtim

REPO = pathlib.Path(__file__).resolve().parents[2]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--rows", type=int, default=100_000)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--config", default=str(REPO / "data" / "paper" / "table4_fjs1_wheel_a.toml"))
    a = p.parse_args()
    model = wtim.Model.from_toml(a.config)
    rng = np.random.default_rng(1)
    load = rng.uniform(30.0, 100.0, a.rows)
    slip = rng.uniform(-0.8, 0.8, a.rows)
    angle = rng.uniform(0.0, 20.0, a.rows)
    model.solve(load[:1000], slip[:1000], angle[:1000])  # warm-up
    vectorised, loop = [], []
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        df = model.solve(load, slip, angle)
        vectorised.append(time.perf_counter() - t0)
        loop.append(model._core.time_solve_loop(load, slip, angle))
    v, c = min(vectorised), min(loop)
    ok = int((df.status == "ok").sum())
    print(f"rows {a.rows} ({ok} ok), best of {a.repeats}")
    print(f"  Model.solve (numpy in, DataFrame out): {v:.3f} s  ({1e6 * v / a.rows:.2f} us/row)")
    print(f"  C++ loop of solve_equilibrium:         {c:.3f} s  ({1e6 * c / a.rows:.2f} us/row)")
    print(f"  ratio {v / c:.3f} (goal <= 1.5)")


if __name__ == "__main__":
    main()
