"""LCM messages decoded by their type's fingerprint (not by channel name, as tools/logs does), from a
log file or from the bus. Nothing from a log or the bus is trusted: a packet that fails to decode is
counted by reason, never raised."""
from collections import Counter

import lcm

from esmpy import build


class Decoder:
    """Every type of the generated package `esm`, by its 8-byte fingerprint."""

    def __init__(self, esm=None):
        esm = esm or build.lcm_types()
        self.types = {}
        for name in dir(esm):
            cls = getattr(esm, name)
            if isinstance(cls, type) and hasattr(cls, "_get_packed_fingerprint"):
                self.types[cls._get_packed_fingerprint()] = cls
        self.refused = Counter()

    def decode(self, channel, data):
        """The message, or None (counted in self.refused) for an unknown type or a malformed packet."""
        cls = self.types.get(bytes(data[:8]))
        if cls is None:
            self.refused[f"{channel}: unknown type"] += 1
            return None
        try:
            return cls.decode(data)
        except Exception as e:  # noqa: BLE001  a hostile packet may fail anywhere inside decode
            self.refused[f"{channel}: malformed {cls.__name__} ({type(e).__name__})"] += 1
            return None


def read_log(path, decoder=None):
    """Yields (timestamp_us, channel, message) for each event of an LCM log that decodes, in order.
    timestamp_us is the logger's receive time: one clock for every channel."""
    decoder = decoder or Decoder()
    log = lcm.EventLog(str(path), "r")
    try:
        for event in log:
            msg = decoder.decode(event.channel, event.data)
            if msg is not None:
                yield event.timestamp, event.channel, msg
    finally:
        log.close()


def count_channels(path):
    """Events per channel in the log, decodable or not."""
    log = lcm.EventLog(str(path), "r")
    try:
        return Counter(event.channel for event in log)
    finally:
        log.close()
