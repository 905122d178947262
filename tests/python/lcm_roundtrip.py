"""Run inside a private network namespace with a multicast route (test_lcm.py):
reads the ground speed that examples/publish_ground_speed.py publishes, then
the soil estimates that a simulated wtim-node publishes.  Prints one JSON line."""
import json
import pathlib
import subprocess
import sys
import time

import wtim.lcm

node_binary = sys.argv[1]
lc = wtim.lcm.LCM()
got = {}
lc.subscribe("WTIM_GROUND_SPEED", lambda ch, m: got.setdefault("speed", m.v_x_m_s))
lc.subscribe("WTIM_BODY_RATE", lambda ch, m: got.setdefault("pitch_rate", m.pitch_rate_rad_s))
lc.subscribe("WTIM_SOIL_ESTIMATE", lambda ch, m: got.setdefault("estimates", []).append(m))
example = pathlib.Path(__file__).resolve().parents[2] / "examples" / "publish_ground_speed.py"
publisher = subprocess.Popen([sys.executable, str(example), "--count", "20", "--rate", "50", "--speed", "0.25",
                              "--gyro", "--pitch-rate", "0.0125"], stdout=subprocess.DEVNULL)
deadline = time.monotonic() + 10.0
while ("speed" not in got or "pitch_rate" not in got) and time.monotonic() < deadline:
    lc.handle(timeout=0.5)
publisher.wait(timeout=30)

node = subprocess.Popen([node_binary, "--sim", "--duration", "6", "--quiet"], stdout=subprocess.DEVNULL)
deadline = time.monotonic() + 30.0
while len(got.get("estimates", [])) < 3 and time.monotonic() < deadline:
    lc.handle(timeout=0.5)
node.wait(timeout=30)
e = got.get("estimates", [])
print(json.dumps({
    "speed": got.get("speed"),
    "pitch_rate": got.get("pitch_rate"),
    "estimates": len(e),
    "types": sorted({type(m).__name__ for m in e}),
    "cohesion_Pa": [m.cohesion_Pa for m in e],
    "node_exit": node.returncode,
}))
