"""wtim.io: candump and lcm-logger files of a simulated drive (wtim-vehicle
writes both, as a robot's recording would be), checked against independent
parses in plain Python, and with corrupt input that must be counted, not
crash or vanish."""
import re
import struct
import warnings

import pytest

import wtim
from conftest import REPO, run

LCM_SYNC = 0xEDA1DA01
CANDUMP_LINE = re.compile(r"^\((\d+\.\d{6})\) (\S+) ([0-9A-F]{3}|[0-9A-F]{8})#([0-9A-F]*)$")


@pytest.fixture(scope="module")
def drive(bin_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("drive")
    code, _, err = run([bin_dir / "wtim-vehicle", "--scenario", "rover4-hil", "--duration", "3", "--out", out])
    assert code == 0, err
    return out


def lcm_events(data):
    """(channel, payload) of every event of an LCM log, by the documented format."""
    events, at = [], 0
    while at < len(data):
        sync, _, _, clen, dlen = struct.unpack_from(">IqqII", data, at)
        assert sync == LCM_SYNC
        at += 28
        channel = data[at:at + clen].decode()
        events.append((channel, data[at + clen:at + clen + dlen]))
        at += clen + dlen
    return events


def test_candump_rows_match_the_log(drive):
    lines = (drive / "bus.log").read_text().splitlines()
    df = wtim.io.read_candump(drive / "bus.log")
    assert len(df) == len(lines)
    for i in (0, len(lines) // 2, len(lines) - 1):
        t, iface, can_id, data = CANDUMP_LINE.match(lines[i]).groups()
        assert df.time_s[i] == pytest.approx(float(t), abs=1e-6)
        assert df.interface[i] == iface and df.id[i] == int(can_id, 16) and df.data[i] == data
        assert df.len[i] == len(data) // 2
    assert df.attrs["malformed"].empty


def test_malformed_candump_lines_are_named_and_counted(drive, tmp_path):
    lines = (drive / "bus.log").read_text().splitlines()
    bad = tmp_path / "bad.log"
    bad.write_text("\n".join([lines[0], "garbage", lines[1], "(1700000000.001000) can0 021#00G0", *lines[2:10]]) + "\n")
    with pytest.warns(UserWarning, match="2 malformed lines skipped"):
        df = wtim.io.read_candump(bad)
    assert len(df) == 10
    assert df.attrs["malformed"].line.tolist() == [2, 4]
    assert df.attrs["malformed"].reason[1] == "bad_data"
    with pytest.raises(ValueError, match="cannot open"):
        wtim.io.read_candump(tmp_path / "missing.log")


def test_candump_through_a_node_config_gives_wheel_quantities(drive):
    config = REPO / "data" / "vehicle" / "rover4-hil-node.toml"
    df = wtim.io.read_candump(drive / "bus.log", node_config=config)
    counters = df.attrs["counters"]
    assert counters["frames"] == len((drive / "bus.log").read_text().splitlines())
    assert counters["measurements"] == len(df) > 0
    assert sorted(df.wheel.unique()) == [0, 1, 2, 3]
    assert (df.time_s.diff().dropna() >= -0.01).all()
    # 3 s of driving forward: the wheels turn forward, whatever their motors' mirroring
    late = df[df.time_s > df.time_s.min() + 2.0]
    assert (late.wheel_speed_rad_s > 0).all()
    with pytest.raises(wtim.ConfigError):
        wtim.io.read_candump(drive / "bus.log", node_config=REPO / "data" / "paper" / "table4_fjs1_wheel_a.toml")


def test_lcm_log_decodes_every_event_of_our_types(drive):
    raw = lcm_events((drive / "inputs.lcmlog").read_bytes())
    frames = wtim.io.read_lcm_log(drive / "inputs.lcmlog")
    for channel in {c for c, _ in raw}:
        payloads = [p for c, p in raw if c == channel]
        df = frames[channel]
        assert len(df) == len(payloads)
        first = wtim._messages.decode(payloads[0])
        assert df.iloc[0].utime == first.utime
    speed = wtim.io.read_lcm_log(drive / "inputs.lcmlog", channel="WTIM_GROUND_SPEED")
    assert speed.v_x_m_s.notna().all() and (speed.time_s.diff().dropna() >= 0).all()


def test_legacy_messages_decode_by_their_fingerprint():
    frames = wtim.io.read_lcm_log(REPO / "tests" / "lcmtypes" / "data" / "soil_estimate_t_v1.lcmlog")
    df = frames["WTIM_SOIL_ESTIMATE"]
    assert len(df) > 0 and "cohesion_Pa" in df.columns


def test_a_corrupt_lcm_log_is_reported_and_read_on(drive, tmp_path):
    data = (drive / "inputs.lcmlog").read_bytes()
    n = len(lcm_events(data))
    cut = 28 + len("WTIM_GROUND_SPEED") + 10  # inside the first event's payload
    first_end = next(i for i in range(cut, len(data)) if data[i:i + 4] == struct.pack(">I", LCM_SYNC))
    # a header that claims 2 GB (liblcm's reader crashed on it), then the rest
    bogus = struct.pack(">IqqII", LCM_SYNC, 0, 0, 5, 0x7FFFFFFF) + b"HELLO"
    corrupt = tmp_path / "corrupt.lcmlog"
    corrupt.write_bytes(data[:first_end] + bogus + data[first_end:])
    with pytest.warns(UserWarning, match="corrupt"):
        frames = wtim.io.read_lcm_log(corrupt)
    assert sum(len(df) for df in frames.values()) == n
    c = next(iter(frames.values())).attrs["corruptions"]
    assert len(c) == 1 and c.offset[0] == first_end
    truncated = tmp_path / "truncated.lcmlog"
    truncated.write_bytes(data[:cut])
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        assert sum(len(df) for df in wtim.io.read_lcm_log(truncated).values()) == 0
