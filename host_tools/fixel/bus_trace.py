"""Reader of the bus-trace files fixel-sim writes and any port can write (docs/bus-trace.md).

    trace = bus_trace.read("run.trace")
    trace.panel, trace.bus            # "st7789-240x240", "spi4" | "i2c"
    for tag, payload in trace.records: ...   # ("C", b"\\x2a"), ("D", ...), ("W", 120000), ...
    bus_trace.commands(trace)         # [(command, parameter/data bytes, frame), ...] (DCS panels)

The full decoder into a panel's RAM is the C one (sim/panel/fx_emu.c, `fixel-sim --replay`).
"""

import struct
from dataclasses import dataclass, field

MAGIC = b"FXBUSTRC"
VERSION = 1
BUS_KINDS = {0: "spi4", 1: "i2c"}


class TraceError(ValueError):
    pass


@dataclass
class Trace:
    panel: str
    bus: str
    records: list = field(default_factory=list)


def parse(data: bytes) -> Trace:
    if len(data) < 11 or data[:8] != MAGIC:
        raise TraceError("not a bus trace (no FXBUSTRC magic)")
    if data[8] != VERSION:
        raise TraceError(f"unknown bus-trace version {data[8]}")
    if data[9] not in BUS_KINDS:
        raise TraceError(f"unknown bus kind {data[9]}")
    n = data[10]
    if 11 + n > len(data):
        raise TraceError("truncated header")
    trace = Trace(data[11:11 + n].decode("ascii"), BUS_KINDS[data[9]])
    i = 11 + n
    while i < len(data):
        if i + 5 > len(data):
            raise TraceError(f"truncated record header at byte {i}")
        tag, size = chr(data[i]), struct.unpack_from("<I", data, i + 1)[0]
        i += 5
        if i + size > len(data):
            raise TraceError(f"truncated record at byte {i - 5}")
        payload = data[i:i + size]
        i += size
        if tag in "WF":
            if size != 4:
                raise TraceError(f"a '{tag}' record of {size} bytes, not 4")
            payload = struct.unpack("<I", payload)[0]
        elif tag == "R":
            if size != 1:
                raise TraceError(f"a reset record of {size} bytes, not 1")
            payload = payload[0]
        elif tag not in "CD":
            raise TraceError(f"unknown record tag {tag!r} at byte {i - 5 - size}")
        trace.records.append((tag, payload))
    return trace


def read(path) -> Trace:
    with open(path, "rb") as f:
        return parse(f.read())


def commands(trace: Trace):
    """MIPI DCS panels: each command byte with the data bytes after it, and its frame
    (-1 before the first frame record)."""
    out, frame = [], -1
    for tag, payload in trace.records:
        if tag == "F":
            frame = payload
        elif tag == "C":
            for b in payload:
                out.append([b, bytearray(), frame])
        elif tag == "D" and out:
            out[-1][1] += payload
    return [(c, bytes(d), f) for c, d, f in out]
