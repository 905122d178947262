#!/usr/bin/env python3
"""`wtim soil-tests` end to end: plate and shear CSVs made from known soil
values with seeded noise, one bad row; the JSON (params like `wtim fit`'s),
the rejected row named by line and column, a single plate width reported as
not separable, bad input answered with an error naming it, and the written
config accepted by `wtim compare`.

    soil_tests_cli_test.py WTIM_BINARY SOURCE_DIR WORK_DIR
"""
import json
import math
import os
import random
import subprocess
import sys

SIGMAS = 4.0  # a recovered value must be within this many of its sigmas of the truth
TRUTH = {"soil.k_c": 1370.0, "soil.k_phi": 814000.0, "soil.sinkage_exponent": 1.0,
         "soil.cohesion": 800.0, "soil.friction_angle_deg": 37.2, "soil.shear_modulus": 0.018}


def write_plates(path, widths, rng, bad_row=False):
    with open(path, "w") as f:
        f.write("test,plate_width_m,sinkage_m,pressure_Pa\n")
        for b in widths:
            for i in range(1, 11):
                z = 0.005 * i
                p = (TRUTH["soil.k_c"] / b + TRUTH["soil.k_phi"]) * z ** TRUTH["soil.sinkage_exponent"]
                f.write(f"b{b},{b},{z},{p + rng.gauss(0, 300):.2f}\n")
        if bad_row:
            f.write("bad,0.05,x,100\n")


def write_shear(path, rng):
    phi = math.radians(TRUTH["soil.friction_angle_deg"])
    with open(path, "w") as f:
        f.write("normal_stress_Pa,shear_displacement_m,shear_stress_Pa\n")
        for s in (5e3, 10e3, 20e3, 30e3):
            for i in range(31):
                j = 0.002 * i
                tau = (TRUTH["soil.cohesion"] + s * math.tan(phi)) * (1 - math.exp(-j / TRUTH["soil.shear_modulus"]))
                f.write(f"{s},{j},{tau + rng.gauss(0, 150):.2f}\n")


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


def main(wtim, source, work):
    os.makedirs(work, exist_ok=True)
    rng = random.Random(7)
    plates, one_width, shear = (os.path.join(work, n) for n in ("plates.csv", "one_width.csv", "shear.csv"))
    write_plates(plates, (0.05, 0.10), rng, bad_row=True)
    write_plates(one_width, (0.05,), rng)
    write_shear(shear, rng)
    failures = []

    config = os.path.join(work, "soil.toml")
    r = run([wtim, "soil-tests", "--plate", plates, "--shear", shear, "--toml", config,
             "--config", os.path.join(source, "data/paper/table4_fjs1_wheel_a.toml")])
    if r.returncode != 0:
        return print(f"FAIL: soil-tests exit {r.returncode}: {r.stderr}") or 1
    out = json.loads(r.stdout)
    for path, truth in TRUTH.items():
        p = out["params"][path]
        if not (p["identifiable"] and abs(p["value"] - truth) <= SIGMAS * p["std"]):
            failures.append(f"{path} = {p['value']} +- {p['std']}, truth {truth}")
    rejected = out["samples"]["plate"]["rejected"]
    if len(rejected) != 1 or "line 22" not in rejected[0]["reason"] or "'sinkage_m' has 'x'" not in rejected[0]["reason"]:
        failures.append(f"the bad row is not reported by line and column: {rejected}")
    if "rejected" not in r.stderr:
        failures.append("the rejected row is not on stderr")

    sweep = run([wtim, "sweep", "--config", config, "--load", "60", "--slip=0:0.4:0.2", "--as-measurements",
                 "--drawbar-sigma", "0.4", "--torque-sigma", "0.02", "--seed", "1"])
    data = os.path.join(work, "sweep.csv")
    with open(data, "w") as f:
        f.write(sweep.stdout)
    r = run([wtim, "compare", "--config", config, "--data", data])
    if r.returncode != 0:
        failures.append(f"wtim compare refuses the written config: {r.stderr}")

    r = run([wtim, "soil-tests", "--plate", one_width])
    one = json.loads(r.stdout)
    for path in ("soil.k_c", "soil.k_phi"):
        if one["params"][path]["value"] is not None or one["params"][path]["identifiable"]:
            failures.append(f"one width: {path} is reported as {one['params'][path]}")
    if one["plate"]["separable"]:
        failures.append("one width: reported as separable")

    # One absurd reading (1e6 Pa among readings of 5-45 kPa) is set aside by the
    # robust fit, named by its line; the soil stays the truth's.
    absurd = os.path.join(work, "absurd.csv")
    with open(plates) as src, open(absurd, "w") as dst:
        lines = [l for l in src if not l.startswith("bad,")]
        lines.insert(5, "b0.05,0.05,0.025,1000000\n")
        dst.writelines(lines)
    r = run([wtim, "soil-tests", "--plate", absurd])
    robust = json.loads(r.stdout) if r.stdout else {}
    if r.returncode != 0 or robust["plate"]["fit"]["outlier_lines"] != [6]:
        failures.append(f"one absurd reading: exit {r.returncode}, {robust.get('plate')}, {r.stderr}")
    else:
        p = robust["params"]["soil.k_phi"]
        if abs(p["value"] - TRUTH["soil.k_phi"]) > SIGMAS * p["std"]:
            failures.append(f"one absurd reading moved k_phi to {p['value']} +- {p['std']}")

    # Pressure that falls as the plate sinks: n ends at the solver's bound,
    # outside the physical bounds.  That is no result: exit 2, no config written.
    falling = os.path.join(work, "falling.csv")
    with open(falling, "w") as f:
        f.write("plate_width_m,sinkage_m,pressure_Pa\n")
        for i in range(1, 11):
            for b in (0.05, 0.1):
                f.write(f"{b},{0.005 * i},{40000.0 / i + rng.gauss(0, 50):.2f}\n")
    not_written = os.path.join(work, "falling.toml")
    r = run([wtim, "soil-tests", "--plate", falling, "--toml", not_written])
    if r.returncode != 2 or os.path.exists(not_written) or "physical bounds" not in r.stderr:
        failures.append(f"an implausible fit: exit {r.returncode}, toml written {os.path.exists(not_written)}, "
                        f"{r.stderr}")

    r = run([wtim, "soil-tests", "--shear", plates])  # a plate file is not a shear file
    if r.returncode == 0 or "unknown column 'plate_width_m'" not in r.stderr:
        failures.append(f"a wrong file is not named: exit {r.returncode}, {r.stderr}")

    for f in failures:
        print("FAIL:", f)
    print("ok" if not failures else f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
