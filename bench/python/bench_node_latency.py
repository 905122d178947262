"""Benchmark (not a test): wtim-node's two latencies on this machine, over
several runs of the built-in sim (four ODrive wheels at 100 Hz, data/node/sim.toml):

- CAN frame -> WTIM_TRACTION_FF, the fast path (goal, issue 17: p99 <= 1 ms
  on the host);
- the newest CAN frame in a soil estimate -> its publication (the solve).

    PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_node_latency.py [--runs 4] [--duration 15]

Each run is `wtim-node --sim --duration D --quiet --lcm-url memq://`; the
figures are the node's own, from its exit summary (docs/interfaces.md), so
that this measures what a user's run prints.  Run it on a quiet machine: the
p99 of a 2-core machine that also builds is the builder's.
"""
import argparse
import pathlib
import re
import statistics
import subprocess

from wtim import _paths

LINES = {
    "estimate": re.compile(r"^latency, newest CAN frame in an estimate -> its publication: p50 ([\d.]+) ms, p99 ([\d.]+) ms"),
    "feed_forward": re.compile(r"^latency, CAN frame -> WTIM_TRACTION_FF: p50 ([\d.]+) ms, p99 ([\d.]+) ms"),
}


def run_once(node, config, duration_s):
    p = subprocess.run([str(node), "--sim", "--config", str(config), "--duration", str(duration_s), "--quiet",
                        "--lcm-url", "memq://"], capture_output=True, text=True, timeout=duration_s + 120)
    if p.returncode != 0:
        raise SystemExit(f"wtim-node failed ({p.returncode}): {p.stderr.strip()}")
    found = {}
    for line in p.stdout.splitlines():
        for key, pattern in LINES.items():
            m = pattern.match(line)
            if m:
                found[key] = (float(m.group(1)), float(m.group(2)))
    missing = set(LINES) - set(found)
    if missing:
        raise SystemExit(f"wtim-node printed no latency line for {sorted(missing)}:\n{p.stdout}")
    return found


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--runs", type=int, default=4)
    p.add_argument("--duration", type=float, default=15.0, help="seconds per run")
    p.add_argument("--config", default=None, help="node config (default: data/node/sim.toml)")
    a = p.parse_args()
    node = _paths.binary("wtim-node")
    config = pathlib.Path(a.config if a.config else _paths.data_file("node/sim.toml"))
    runs = [run_once(node, config, a.duration) for _ in range(a.runs)]
    print(f"wtim-node --sim, {config.name}, {a.runs} runs of {a.duration:g} s")
    print("| latency | p50 [ms], per run | p99 [ms], per run | worst p99 [ms] |")
    print("|---|---|---|---|")
    for key, title in (("feed_forward", "CAN frame -> WTIM_TRACTION_FF"), ("estimate", "newest CAN frame -> soil estimate")):
        p50 = [r[key][0] for r in runs]
        p99 = [r[key][1] for r in runs]
        print(f"| {title} | {', '.join(f'{v:.3g}' for v in p50)} | {', '.join(f'{v:.3g}' for v in p99)} | "
              f"{max(p99):.3g} |")
    print(f"median p99 of the fast path: {statistics.median(r['feed_forward'][1] for r in runs):.3g} ms (goal <= 1 ms)")


if __name__ == "__main__":
    main()
