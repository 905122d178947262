"""Publishes WTIM_GROUND_SPEED, the robot's velocity over ground, for
wtim-node: from an independent source (visual odometry, a GNSS/INS, a
total station), never from the wheels' own odometry (docs/bringup.md).
With --gyro, also WTIM_BODY_RATE, the IMU's angular rates: the node adds the
pitch rate to each encoder's wheel speed for slip.

    PYTHONPATH=build/python /usr/bin/python3 examples/publish_ground_speed.py --speed 0.2 --sigma 0.01 [--gyro]

Here the sources are constants; replace read_velocity() and read_body_rate() with yours.
"""
import argparse
import time

import wtim.lcm
import wtim.msg


def read_velocity(args):
    """(v_x, v_y) in the body frame [m/s] and its one-sigma noise [m/s]."""
    return args.speed, 0.0, args.sigma


def read_body_rate(args):
    """(roll, pitch, yaw) rates about x, y, z of the body frame [rad/s], pitch
    positive nose going down, and their one-sigma noise [rad/s]."""
    return 0.0, args.pitch_rate, 0.0, args.gyro_sigma


def publish_body_rate(lc, args):
    roll, pitch, yaw, sigma = read_body_rate(args)
    m = wtim.msg.body_rate_t()
    m.utime = int(time.time() * 1e6)
    m.roll_rate_rad_s, m.pitch_rate_rad_s, m.yaw_rate_rad_s, m.sigma_rad_s = roll, pitch, yaw, sigma
    lc.publish("WTIM_BODY_RATE", m)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--url", default="", help="LCM URL (default: LCM's udpm)")
    p.add_argument("--rate", type=float, default=20.0, help="messages per second")
    p.add_argument("--count", type=int, default=0, help="stop after this many (0: run until Ctrl-C)")
    p.add_argument("--speed", type=float, default=0.2)
    p.add_argument("--sigma", type=float, default=0.01)
    p.add_argument("--gyro", action="store_true", help="also publish WTIM_BODY_RATE")
    p.add_argument("--pitch-rate", type=float, default=0.0, help="[rad/s], with --gyro")
    p.add_argument("--gyro-sigma", type=float, default=0.001, help="[rad/s], with --gyro")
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
            if args.gyro:
                publish_body_rate(lc, args)
            sent += 1
            time.sleep(1.0 / args.rate)
    except KeyboardInterrupt:
        pass
    print(f"published {sent} WTIM_GROUND_SPEED messages" + (f" and {sent} WTIM_BODY_RATE" if args.gyro else ""))


if __name__ == "__main__":
    main()
