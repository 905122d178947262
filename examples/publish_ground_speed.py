"""Publishes WTIM_GROUND_SPEED, the robot's velocity over ground, for
wtim-node: from an independent source (visual odometry, a GNSS/INS, a
total station), never from the wheels' own odometry (docs/bringup.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/publish_ground_speed.py --speed 0.2 --sigma 0.01

Here the source is a constant; replace read_velocity() with yours.
"""
import argparse
import time

import wtim.lcm
import wtim.msg


def read_velocity(args):
    """(v_x, v_y) in the body frame [m/s] and its one-sigma noise [m/s]."""
    return args.speed, 0.0, args.sigma


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--url", default="", help="LCM URL (default: LCM's udpm)")
    p.add_argument("--rate", type=float, default=20.0, help="messages per second")
    p.add_argument("--count", type=int, default=0, help="stop after this many (0: run until Ctrl-C)")
    p.add_argument("--speed", type=float, default=0.2)
    p.add_argument("--sigma", type=float, default=0.01)
    args = p.parse_args()
    lc = wtim.lcm.LCM(args.url)
    sent = 0
    try:
        while args.count == 0 or sent < args.count:
            v_x, v_y, sigma = read_velocity(args)
            m = wtim.msg.ground_speed_t()
            m.utime = int(time.time() * 1e6)
            m.source = wtim.msg.ground_speed_t.SOURCE_VEHICLE
            m.v_x_m_s, m.v_y_m_s, m.sigma_m_s = v_x, v_y, sigma
            lc.publish("WTIM_GROUND_SPEED", m)
            sent += 1
            time.sleep(1.0 / args.rate)
    except KeyboardInterrupt:
        pass
    print(f"published {sent} WTIM_GROUND_SPEED messages")


if __name__ == "__main__":
    main()
