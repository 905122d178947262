"""Run inside a private network namespace with a multicast route (test_lcm.py):
reads the ground speed that examples/publish_ground_speed.py publishes, then
the soil estimates that a simulated wtim-node publishes; then, end to end,
the estimates of a simulated node whose only ground speed is the example's
([sim] ground_speed = "lcm", the plant's constant 0.1 m/s published from
Python as a robot's odometry would be).  Prints one JSON line."""
import json
import pathlib
import subprocess
import sys
import tempfile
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

# End to end: the node's ground speed comes from the example, over LCM.
repo = pathlib.Path(__file__).resolve().parents[2]
sim_toml = (repo / "data" / "node" / "sim.toml").read_text()
plant = repo / "data" / "plant" / "rover4_rear_heavy.toml"
sim_toml = sim_toml.replace('plant = "../plant/rover4_rear_heavy.toml"',
                            f'plant = "{plant}"\nground_speed = "lcm"')
fed = []
lc.subscribe("WTIM_SOIL_ESTIMATE", lambda ch, m: fed.append(m))
with tempfile.TemporaryDirectory() as tmp:
    config = pathlib.Path(tmp) / "sim_lcm_speed.toml"
    config.write_text(sim_toml)
    publisher = subprocess.Popen([sys.executable, str(example), "--rate", "50", "--speed", "0.1", "--sigma", "0.001"],
                                 stdout=subprocess.DEVNULL)
    fed_node = subprocess.Popen([node_binary, "--sim", "--config", str(config), "--duration", "8", "--quiet"],
                                stdout=subprocess.DEVNULL)
    deadline = time.monotonic() + 40.0
    while fed_node.poll() is None and time.monotonic() < deadline:
        lc.handle(timeout=0.2)
    fed_node.wait(timeout=30)
    publisher.terminate()
    publisher.wait(timeout=10)
STALE = 8  # soil_estimate_t.QUALITY_STALE_INPUT
print(json.dumps({
    "speed": got.get("speed"),
    "pitch_rate": got.get("pitch_rate"),
    "estimates": len(e),
    "types": sorted({type(m).__name__ for m in e}),
    "cohesion_Pa": [m.cohesion_Pa for m in e],
    "node_exit": node.returncode,
    "fed_estimates": len(fed),
    "fed_last_cohesion_Pa": fed[-1].cohesion_Pa if fed else None,
    "fed_last_friction_angle_rad": fed[-1].friction_angle_rad if fed else None,
    "fed_last_stale": bool(fed[-1].quality_flags & STALE) if fed else None,
    "fed_node_exit": fed_node.returncode,
}))
