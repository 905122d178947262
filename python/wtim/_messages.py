"""Decoding LCM messages of our types by their fingerprint: the first 8 bytes
of every LCM message name its type, so no channel table is needed here."""
import struct

from . import msg as _msg


def _types():
    out = {}
    for name in dir(_msg):
        t = getattr(_msg, name)
        if isinstance(t, type) and hasattr(t, "_get_packed_fingerprint"):
            out[t._get_packed_fingerprint()] = t
    return out


TYPES_BY_FINGERPRINT = _types()


def message_type(data):
    """The wtim.msg type of an encoded message, or None."""
    return TYPES_BY_FINGERPRINT.get(bytes(data[:8])) if len(data) >= 8 else None


def decode(data):
    """The decoded message, or None when the type is not one of ours.
    Raises ValueError for a message of our type whose body is corrupt."""
    t = message_type(data)
    if t is None:
        return None
    try:
        return t.decode(data)
    except (struct.error, ValueError, IndexError) as e:
        raise ValueError(f"a {t.__name__} that does not decode: {e}") from None


def fields(message):
    """A decoded message as {field: value}, in the .lcm file's order."""
    return {slot: getattr(message, slot) for slot in message.__slots__}
