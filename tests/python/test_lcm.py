"""wtim.lcm: live LCM through liblcm, in a private network namespace (the
udpm multicast needs a route; ../shared/notes/vcan-under-qemu.md)."""
import json
import math
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
NETNS = "ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec \"$0\" \"$@\""


def netns_available():
    return shutil.which("unshare") and shutil.which("ip") and \
        subprocess.run(["unshare", "-rn", "true"], capture_output=True).returncode == 0


def test_reads_back_its_own_message_and_the_nodes_estimates_fed_by_it(bin_dir):
    if not netns_available():
        if os.environ.get("WTIM_REQUIRE_TOOLS") == "1":
            pytest.fail("unshare and ip are required (WTIM_REQUIRE_TOOLS=1)")
        pytest.skip("no private network namespace here (unshare -rn, ip)")
    p = subprocess.run(["unshare", "-rn", "sh", "-c", NETNS, sys.executable, HERE / "lcm_roundtrip.py",
                        bin_dir / "wtim-node"], capture_output=True, text=True, timeout=120, env=os.environ)
    assert p.returncode == 0, p.stderr
    r = json.loads(p.stdout.strip().splitlines()[-1])
    assert r["speed"] == 0.25
    assert r["pitch_rate"] == 0.0125
    assert r["estimates"] >= 3 and r["types"] == ["soil_estimate_t"]
    assert all(c > 0 for c in r["cohesion_Pa"])
    assert r["node_exit"] == 0
    # End to end: a node whose only ground speed is the example's, over LCM,
    # recovers the plant's FJS-1 (c 800 Pa, phi 37.2 deg) within issue 3's
    # accuracy targets (the parameter table's: c 300 Pa, phi 1.5 deg).
    assert r["fed_node_exit"] == 0
    assert r["fed_estimates"] >= 3
    assert not r["fed_last_stale"]
    assert abs(r["fed_last_cohesion_Pa"] - 800.0) < 300.0
    assert abs(math.degrees(r["fed_last_friction_angle_rad"]) - 37.2) < 1.5


def test_callback_errors_surface_in_handle():
    import wtim.lcm
    lc = wtim.lcm.LCM("memq://")

    def boom(channel, message):
        raise RuntimeError("callback failed")

    lc.subscribe("X", boom)
    lc.publish("X", b"12345678")
    with pytest.raises(RuntimeError, match="callback failed"):
        lc.handle(timeout=1.0)
    assert lc.handle(timeout=0.05) is False
    with pytest.raises(ValueError, match="cannot open"):
        wtim.lcm.LCM("nonsense://")
