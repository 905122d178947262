#!/usr/bin/python3
"""Plots wtim-node --estimates-csv: c, phi and K with their 1-sigma band
against time, and the plant's truth when its config is given.

  plot_estimates.py --csv out/node/estimates.csv --plant data/plant/rover4_rear_heavy.toml --out out/node/estimates.png
"""
import argparse
import csv
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PANELS = [  # column, std column, label, scale to the plotted unit, truth key in [soil]
    ("cohesion_Pa", "cohesion_std_Pa", "c [kPa]", 1e-3, "cohesion"),
    ("friction_angle_deg", "friction_angle_std_deg", "φ [deg]", 1.0, "friction_angle_deg"),
    ("shear_modulus_m", "shear_modulus_std_m", "K [mm]", 1e3, "shear_modulus"),
]


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_estimates.py: {path} has no estimates")
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--csv", required=True)
    ap.add_argument("--plant", help="the plant config whose [soil] is the truth")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    rows = read_rows(args.csv)
    truth = {}
    if args.plant:
        with open(args.plant, "rb") as f:
            truth = tomllib.load(f).get("soil", {})
    t0 = float(rows[0]["time_s"])
    t = [float(r["time_s"]) - t0 for r in rows]
    fig, axes = plt.subplots(len(PANELS), 1, sharex=True, figsize=(7, 7))
    for ax, (col, std, label, scale, key) in zip(axes, PANELS):
        v = [float(r[col]) * scale for r in rows]
        s = [float(r[std]) * scale for r in rows]
        ax.fill_between(t, [a - b for a, b in zip(v, s)], [a + b for a, b in zip(v, s)], alpha=0.3, label="±1σ")
        ax.plot(t, v, label="estimate")
        if key in truth:
            ax.axhline(truth[key] * scale, color="k", linestyle="--", label="plant truth")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right")
    axes[0].set_title("wtim-node --sim: online soil estimate over CAN, 4 wheels at 100 Hz")
    axes[-1].set_xlabel("time since the first estimate [s]")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
