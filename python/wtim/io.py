"""Reading logs into DataFrames through the project's own readers: candump -L
logs (the drivers' parser, which names every malformed line) and lcm-logger
files (io/lcm_log.h, which checks every event header and resynchronises after
a corrupt region).  What is skipped is counted in `df.attrs`, never dropped
silently."""
import warnings

import pandas as pd

from . import _messages, _wtim


def read_candump(path, node_config=None):
    """One row per frame: time_s, interface, id, extended, remote, error, fd,
    len, data (hex).  df.attrs["malformed"] lists the lines that were not
    frames, with their reason; a warning says how many.

    With a node config (the TOML of wtim-node), the frames go through the
    node's own decoder (ODrive CAN Simple or CiA 402), drivetrain and wheel
    map instead: one row per wheel measurement (time_s, wheel, node_id,
    motor_speed_rad_s, wheel_speed_rad_s, motor_current_A, motor_torque_Nm,
    wheel_torque_Nm, torque_source), and df.attrs["counters"] says how many
    frames were decoded and why the others were rejected."""
    if node_config is not None:
        columns, counters = _wtim.read_candump_wheels(str(path), str(node_config))
        df = pd.DataFrame(columns)
        df.attrs["counters"] = counters
        if counters["malformed_lines"]:
            warnings.warn(f"{path}: {counters['malformed_lines']} malformed lines skipped", stacklevel=2)
        return df
    columns, malformed, blank = _wtim.read_candump(str(path))
    df = pd.DataFrame(columns)
    df.attrs["malformed"] = pd.DataFrame(malformed, columns=["line", "reason"])
    df.attrs["blank_lines"] = blank
    if malformed:
        first = malformed[0]
        warnings.warn(f"{path}: {len(malformed)} malformed lines skipped (first: line {first[0]}, {first[1]})",
                      stacklevel=2)
    return df


def _frame(events):
    rows = []
    for channel, timestamp_us, number, offset, message in events:
        row = {"time_s": timestamp_us * 1e-6, "event_number": number}
        row.update(_messages.fields(message))
        rows.append(row)
    return pd.DataFrame(rows)


def read_lcm_log(path, channel=None):
    """The messages of an lcm-logger file, decoded with wtim.msg.

    Returns {channel: DataFrame} (time_s is the logger's receive time), or
    one DataFrame when `channel` is given.  Events of types that are not ours
    are counted in attrs["undecoded"]; corrupt regions (with their byte
    offset) in attrs["corruptions"], and a warning names the first."""
    events, corruptions = _wtim.read_lcm_log(str(path))
    by_channel, undecoded, bad = {}, {}, []
    for ch, ts, number, offset, data in events:
        if channel is not None and ch != channel:
            continue
        try:
            message = _messages.decode(data)
        except ValueError as e:
            bad.append((offset, ch, str(e)))
            continue
        if message is None:
            undecoded[ch] = undecoded.get(ch, 0) + 1
            continue
        by_channel.setdefault(ch, []).append((ch, ts, number, offset, message))
    frames = {ch: _frame(evs) for ch, evs in by_channel.items()}
    corrupt = pd.DataFrame(corruptions, columns=["offset", "skipped_bytes", "reason"])
    undecodable = pd.DataFrame(bad, columns=["offset", "channel", "reason"])
    for df in frames.values():
        df.attrs.update(corruptions=corrupt, undecoded=dict(undecoded), undecodable=undecodable)
    if corruptions:
        o, n, why = corruptions[0]
        warnings.warn(f"{path}: {len(corruptions)} corrupt regions skipped (first at byte {o}: {why})", stacklevel=2)
    if bad:
        warnings.warn(f"{path}: {len(bad)} messages of our types did not decode (first at byte {bad[0][0]})",
                      stacklevel=2)
    if channel is None:
        return frames
    df = frames.get(channel, pd.DataFrame())
    df.attrs.update(corruptions=corrupt, undecoded=dict(undecoded), undecodable=undecodable)
    return df
