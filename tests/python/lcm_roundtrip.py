"""Run inside a private network namespace with a multicast route (test_lcm.py):
publishes a ground speed and reads it back, then reads the soil estimates
that a simulated wtim-node publishes.  Prints one JSON line."""
import json
import subprocess
import sys
import time

import wtim.lcm
import wtim.msg

node_binary = sys.argv[1]
lc = wtim.lcm.LCM()
got = {}
lc.subscribe("WTIM_GROUND_SPEED", lambda ch, m: got.setdefault("speed", m.v_x_m_s))
lc.subscribe("WTIM_SOIL_ESTIMATE", lambda ch, m: got.setdefault("estimates", []).append(m))
speed = wtim.msg.ground_speed_t()
speed.utime, speed.v_x_m_s, speed.sigma_m_s = 1, 0.25, 0.01
lc.publish("WTIM_GROUND_SPEED", speed)
lc.handle(timeout=2.0)

node = subprocess.Popen([node_binary, "--sim", "--duration", "6", "--quiet"], stdout=subprocess.DEVNULL)
deadline = time.monotonic() + 30.0
while len(got.get("estimates", [])) < 3 and time.monotonic() < deadline:
    lc.handle(timeout=0.5)
node.wait(timeout=30)
e = got.get("estimates", [])
print(json.dumps({
    "speed": got.get("speed"),
    "estimates": len(e),
    "types": sorted({type(m).__name__ for m in e}),
    "cohesion_Pa": [m.cohesion_Pa for m in e],
    "node_exit": node.returncode,
}))
