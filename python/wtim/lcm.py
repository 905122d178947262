"""Live LCM from Python.  Debian has no Python LCM package, so this wraps
liblcm through the extension; messages are the lcm-gen types of wtim.msg.

    import wtim.lcm, wtim.msg
    lc = wtim.lcm.LCM()                       # LCM's default udpm:// url
    lc.subscribe("WTIM_SOIL_ESTIMATE", lambda channel, msg: print(msg.cohesion_Pa))
    lc.publish("WTIM_GROUND_SPEED", wtim.msg.ground_speed_t())
    while lc.handle(timeout=1.0): pass
"""
from . import _messages, _wtim


class LCM:
    def __init__(self, url=""):
        self._core = _wtim.LcmCore(url)
        self._callbacks = []  # kept alive with the subscriptions

    def publish(self, channel, message):
        """Publishes a wtim.msg message (anything with encode()) or bytes."""
        data = message if isinstance(message, (bytes, bytearray)) else message.encode()
        self._core.publish(channel, bytes(data))

    def subscribe(self, channel, callback, raw=False):
        """callback(channel, message): decoded when the type is ours (else
        bytes), or always bytes with raw=True.  `channel` is a regex, as in LCM."""

        def dispatch(ch, data, recv_utime):
            message = data if raw else (_messages.decode(data) or data)
            callback(ch, message)

        self._callbacks.append(dispatch)
        self._core.subscribe(channel, dispatch)

    def handle(self, timeout=None):
        """Dispatches one message; waits up to `timeout` seconds (None: forever).
        Returns False on timeout.  A callback's exception is raised here."""
        if timeout is None:
            while not self._core.handle(3600.0):
                pass
            return True
        return self._core.handle(float(timeout))
