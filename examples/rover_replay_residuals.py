#!/usr/bin/env python3
"""What a replay of the MuJoCo rover says about its own fit (docs/vehicle.md,
scenario 3): each wheel's torque residual, the rear wheels' near zero slip,
and the estimates' worst errors against the rover's soil (FJS-1), from 20 s on.

    build/bin/wtim-vehicle --scenario rover4-hil --duration 60 --out out/hil --no-plots
    build/bin/wtim-node --config data/vehicle/rover4-hil-node.toml --replay out/hil/bus.log \\
        --replay-lcm out/hil/inputs.lcmlog --lcm-url "file://out/hil/node.lcmlog?mode=w" --quiet
    PYTHONPATH=build/python /usr/bin/python3 examples/rover_replay_residuals.py out/hil/node.lcmlog
"""
import sys

import numpy as np

import wtim.io

EPOCH_S = 1.7e9             # rover4-hil.toml [hil] epoch_s
FROM_S = 20.0               # the window has filled and settled
TRUTH = {"c_Pa": 800.0, "phi_deg": 37.2, "K_m": 0.020}  # data/paper/table4_fjs1_wheel_a.toml
NEAR_ZERO_SLIP = (-0.05, 0.0)  # where torque is steepest in slip
REAR_WHEELS = (2, 3)


def main(path):
    states = wtim.io.read_lcm_log(path, channel="WTIM_WHEEL_STATE")
    states = states[states.sample_utime * 1e-6 - EPOCH_S > FROM_S]
    sd = states.groupby("wheel_index").torque_residual_Nm.std()
    print("torque residual SD by wheel [N.m]:", ", ".join(f"{w}: {v:.3f}" for w, v in sd.items()))
    rear = states[states.wheel_index.isin(REAR_WHEELS)]
    near = rear[(rear.slip > NEAR_ZERO_SLIP[0]) & (rear.slip <= NEAR_ZERO_SLIP[1])]
    print(f"rear wheels, slip in ({NEAR_ZERO_SLIP[0]}, {NEAR_ZERO_SLIP[1]}]: {len(near)} samples, "
          f"mean residual {near.torque_residual_Nm.mean():.3f} N.m")
    est = wtim.io.read_lcm_log(path, channel="WTIM_SOIL_ESTIMATE")
    est = est[est.estimate_utime * 1e-6 - EPOCH_S >= FROM_S]
    phi_deg = np.rad2deg(est.friction_angle_rad)
    print(f"{len(est)} estimates from {FROM_S:.0f} s: worst error c {np.abs(est.cohesion_Pa - TRUTH['c_Pa']).max():.0f} Pa, "
          f"phi {np.abs(phi_deg - TRUTH['phi_deg']).max():.2f} deg, "
          f"K {1e3 * np.abs(est.shear_modulus_m - TRUTH['K_m']).max():.2f} mm; "
          f"converged {np.mean((est.quality_flags & 1) != 0):.0%}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
