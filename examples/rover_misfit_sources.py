#!/usr/bin/env python3
"""Where the MuJoCo rover's remaining misfit and bias come from (docs/vehicle.md,
"What is left"; issue 16).  Runs rover4-hil for 60 s with its sensor noise off
and the plant logged every step, replays it through wtim-node, and
compares what the node saw with the plant's own state at the same CAN frames:

 1. the two-step limit cycle near zero slip: the slip's second difference
    from step to step, per wheel (a smooth run has ~1e-6);
 2. each block mean's error sources, as torque [N m] through the model with
    the true soil: the measured torque against the plant's soil moment, the
    node's slip and its load against the plant's (the load cell carries the
    plant's normal damper too: their correlation is printed);
 3. batch fits (`wtim fit`) of the last 5 s, the node's window, with the
    plant's true slip, load and torque, and then with one of them replaced by
    what the node had.  The input whose swap moves the soil is the bias.

    PYTHONPATH=build/python /usr/bin/python3 examples/rover_misfit_sources.py [--out DIR]

Takes about 20 s (the plant's log of every step is 0.1 GB).
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys

import numpy as np
import pandas as pd

import wtim
import wtim.io
from wtim import _paths

REPO = pathlib.Path(__file__).resolve().parents[1]
SPEC = REPO / "data" / "vehicle" / "rover4-hil.toml"
NODE_CONFIG = REPO / "data" / "vehicle" / "rover4-hil-node.toml"
TRUTH = REPO / "data" / "paper" / "table4_fjs1_wheel_a.toml"
EPOCH_S = 1.7e9                 # rover4-hil.toml [hil] epoch_s
WHEELS = ("l1", "r1", "l2", "r2")
FRAMES_PER_BLOCK = 10           # 100 Hz telemetry, 10 Hz block means (rover4-hil-node.toml)
FRAME_PERIOD_S = 0.01
FROM_S = 20.0                   # the window has filled and settled
WINDOW_S = 5.0                  # the node's window: 200 block means of 4 wheels
NOISE_KEYS = ("velocity_noise_rev_s", "current_noise_A", "ground_speed_noise_m_s", "load_noise_N",
              "sinkage_noise_m", "gyro_noise_rad_s")


def run(out):
    """rover4-hil without sensor noise, logged every step, and the node's replay of it."""
    text = SPEC.read_text()
    text = re.sub(r"^soil = \"([^\"]+)\"", lambda m: f'soil = "{(SPEC.parent / m.group(1)).resolve()}"', text,
                  flags=re.M)
    for key in NOISE_KEYS:
        text, n = re.subn(rf"^{key} = [^\s#]+", f"{key} = 0.0", text, flags=re.M)
        assert n == 1, key
    out.mkdir(parents=True, exist_ok=True)
    (out / "rover.toml").write_text(text)
    step_s = re.search(r"^timestep = ([^\s#]+)", text, flags=re.M).group(1)  # log every step: the cycle is two
    subprocess.run([_paths.binary("wtim-vehicle"), "--scenario", "rover4-hil", "--config", str(out / "rover.toml"),
                    "--duration", "60", "--out", str(out), "--no-plots", "--log-interval", step_s],
                   check=True, capture_output=True)
    subprocess.run([_paths.binary("wtim-node"), "--config", str(NODE_CONFIG), "--replay", str(out / "bus.log"),
                    "--replay-lcm", str(out / "inputs.lcmlog"), "--lcm-url", f"file://{out / 'node.lcmlog'}?mode=w",
                    "--quiet"], check=True, capture_output=True)


def at_frames(plant, t_end, column):
    """The plant's `column` at the block's CAN frames, averaged as the node averages them."""
    frames = t_end[:, None] - FRAME_PERIOD_S * np.arange(FRAMES_PER_BLOCK)[None, :]
    return np.interp(frames, plant.t_s.values, plant[column].values).mean(axis=1)


def limit_cycle(forces):
    print("1. two-step oscillation (|second difference of slip| from step to step, from 4 s on):")
    for name in WHEELS:
        slip = forces[(forces.wheel == name) & (forces.t_s > 4.0)].slip.values
        d2 = np.abs(slip[2:] - 2 * slip[1:-1] + slip[:-2])
        print(f"   {name}: p99 {np.quantile(d2, 0.99):.1e}, max {d2.max():.1e}")


def blocks(states, forces, model):
    print("2. block means from 20 s on, as torque SD [N m] (mean):")
    rows = []
    for w, name in enumerate(WHEELS):
        s = states[(states.wheel_index == w) & (states.t > FROM_S)]
        p = forces[forces.wheel == name]
        t = s.t.values
        slip, soil_load = at_frames(p, t, "slip"), at_frames(p, t, "Fz2_N")
        moment, damper = at_frames(p, t, "My2_Nm"), at_frames(p, t, "damper_N")
        with_true_inputs = model.solve(soil_load, slip).torque_Nm.values
        with_node_slip = model.solve(soil_load, s.slip.values).torque_Nm.values
        with_node_inputs = model.solve(s.normal_load_N.values, s.slip.values).torque_Nm.values
        parts = {"measured - plant's soil moment": s.wheel_torque_Nm.values + moment,
                 "node's slip": with_true_inputs - with_node_slip,
                 "node's load": with_node_slip - with_node_inputs,
                 "total residual": s.wheel_torque_Nm.values - with_node_inputs}
        load_error = s.normal_load_N.values - soil_load
        print(f"   {name}: " + "; ".join(f"{k} {v.std():.3f} ({v.mean():+.3f})" for k, v in parts.items())
              + f"; load error SD {load_error.std():.2f} N, correlation with the damper "
                f"{np.corrcoef(load_error, damper)[0, 1]:.3f}")
        rows.append(pd.DataFrame({"t": t, "wheel": w, "true_slip": slip, "true_load_N": soil_load,
                                  "true_torque_Nm": -moment, "slip": s.slip.values,
                                  "load_N": s.normal_load_N.values, "torque_Nm": s.wheel_torque_Nm.values}))
    return pd.concat(rows)


def fit_config(out):
    """The node config's model tables, without the node's own."""
    text = NODE_CONFIG.read_text()
    path = out / "fit.toml"
    path.write_text(text[:text.index("\n[node]")] + "\n")
    return path


def fits(table, out):
    last = table[table.t > table.t.max() - WINDOW_S]
    print(f"3. batch fits of the last {WINDOW_S:.0f} s ({len(last)} block means), "
          "true inputs with one replaced by the node's:")
    config = fit_config(out)
    failed = 0
    for label, swap in [("plant's truth", None), ("node's slip", "slip"), ("node's load", "load_N"),
                        ("node's torque", "torque_Nm"), ("all the node's", "all")]:
        data = pd.DataFrame({"slip": last.true_slip, "load_N": last.true_load_N, "torque_Nm": last.true_torque_Nm,
                             "torque_std_Nm": 0.03, "trial": last.wheel})
        for column in (["slip", "load_N", "torque_Nm"] if swap == "all" else [swap] if swap else []):
            data[column] = last[column].values
        csv = out / "fit.csv"
        data.to_csv(csv, index=False)
        r = subprocess.run([_paths.binary("wtim"), "fit", "--config", str(config), "--data", str(csv), "--quiet"],
                           capture_output=True, text=True)
        result = json.loads(r.stdout) if r.returncode == 0 else {}
        if r.returncode != 0 or result.get("failed"):  # a failed fit is never printed as a soil
            print(f"   {label}: the fit failed: {r.stderr.strip() or result.get('failed')}")
            failed += 1
            continue
        p = result["params"]
        c, phi, K = (p[k] for k in ("soil.cohesion", "soil.friction_angle_deg", "soil.shear_modulus"))
        print(f"   {label:15s} c {c['value']:6.0f} ± {c['std']:3.0f} Pa, phi {phi['value']:5.2f} ± {phi['std']:.2f} deg, "
              f"K {1e3 * K['value']:5.2f} ± {1e3 * K['std']:.2f} mm")
    return failed


def main():
    a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("--out", default="out/rover_misfit")
    out = pathlib.Path(a.parse_args().out).resolve()
    run(out)
    forces = pd.read_csv(out / "wheel_forces.csv")
    states = wtim.io.read_lcm_log(out / "node.lcmlog", channel="WTIM_WHEEL_STATE")
    states["t"] = states.sample_utime * 1e-6 - EPOCH_S
    model = wtim.Model.from_toml(TRUTH)
    limit_cycle(forces)
    return 1 if fits(blocks(states, forces, model), out) else 0


if __name__ == "__main__":
    sys.exit(main())
