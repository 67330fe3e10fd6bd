#!/usr/bin/env python3
"""Writes the C3D fixtures of this folder and the malformed C3D files of ../bad/c3d. Run from this
folder; the files are committed, so this documents (and regenerates) them.

The fixtures are one trial written three ways (Intel float, DEC float, MIPS integer storage):
the 24 markers of a Plug-in Gait upper and lower body plus one unlabelled marker, 10 frames at
50 Hz, in millimetres with Z up. Marker m of frame f sits at
    x = 100 m + 10 f,  y = 20 m,  z = 1000 + 5 m
except that LFIN is not seen in frame 3 (a negative residual word).

../bad/c3d/huge_residual.c3d is not made here: the C3D fuzzer found it (a file cut short whose
residual words, read with truncated=keep, are far beyond an integer's range) and it is kept as
it was found."""
import os
import struct

LABELS = ["LFHD", "RFHD", "LBHD", "RBHD", "C7", "T10", "CLAV", "STRN", "LSHO", "LELB", "LWRA",
          "LWRB", "LFIN", "RSHO", "RELB", "RWRA", "RWRB", "RFIN", "LASI", "RASI", "LPSI", "RPSI",
          "LKNE", "LANK", "LTOE", "RKNE", "RANK", "RTOE", ""]
FRAMES, RATE = 10, 50.0
UNSEEN = (3, LABELS.index("LFIN"))


def position(f, m):
    return (100.0 * m + 10.0 * f, 20.0 * m, 1000.0 + 5.0 * m)


class Encoder:
    def __init__(self, processor):
        self.processor = processor
        self.order = ">" if processor == 86 else "<"

    def u16(self, v):
        return struct.pack(self.order + "H", v & 0xFFFF)

    def i16(self, v):
        return struct.pack(self.order + "h", v)

    def f32(self, v):
        if self.processor == 85:  # DEC: IEEE of 4 v with its 16-bit halves swapped
            q = struct.pack("<f", 4.0 * v)
            return q[2:4] + q[0:2]
        return struct.pack(self.order + "f", v)


def parameter(enc, name, kind, dims, data, last=False):
    body = bytes([kind & 0xFF, len(dims)]) + bytes(dims) + data + b"\x00"
    offset = 0 if last else 2 + len(body)
    return bytes([len(name), 1]) + name.encode() + enc.i16(offset) + body


def c3d(processor=84, float_storage=True, scale=None, labels=LABELS, frames=FRAMES, rate=RATE,
        declared=None, units="mm", truncate=None, analog=0):
    enc = Encoder(processor)
    scale = scale if scale is not None else (-1.0 if float_storage else 0.5)
    width = max(1, max(len(l) for l in labels))
    label_bytes = b"".join(l.ljust(width).encode() for l in labels)
    group = bytes([5, 0xFF]) + b"POINT" + enc.i16(3) + b"\x00"
    records = [group]
    declared = frames if declared is None else declared
    params = [("USED", 2, [], enc.i16(len(labels))), ("SCALE", 4, [], enc.f32(scale)),
              ("RATE", 4, [], enc.f32(rate)), ("LABELS", -1, [width, len(labels)], label_bytes),
              ("UNITS", -1, [len(units)], units.encode()), ("X_SCREEN", -1, [2], b"+X"),
              ("Y_SCREEN", -1, [2], b"+Z")]
    section = b""
    for i, (name, kind, dims, data) in enumerate(params):
        records.append(parameter(enc, name, kind, dims, data, last=i == len(params) - 1))
    section = b"".join(records)
    blocks = (4 + len(section) + 511) // 512
    data_start = 2 + blocks
    header = bytes([2, 0x50]) + enc.u16(len(labels)) + enc.u16(analog) + enc.u16(1) + \
        enc.u16(declared) + enc.u16(0) + enc.f32(scale) + enc.u16(data_start) + enc.u16(0) + \
        enc.f32(rate)
    header = header.ljust(512, b"\x00")
    params_block = (bytes([1, 0x50, blocks, processor]) + section).ljust(512 * blocks, b"\x00")
    data = b""
    for f in range(frames):
        for m in range(len(labels)):
            x, y, z = position(f, m)
            seen = (f, m) != UNSEEN
            if float_storage:
                data += enc.f32(x) + enc.f32(y) + enc.f32(z) + enc.f32(2.0 if seen else -1.0)
            else:
                data += b"".join(enc.i16(round(v / (scale or 1.0))) for v in (x, y, z)) + \
                    enc.i16(4 if seen else -1)
        data += (enc.f32(0.0) if float_storage else enc.i16(0)) * analog
    out = header + params_block + data
    return out if truncate is None else out[:truncate]


def write(path, data):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)


write("pig_intel_float.c3d", c3d(84, True))
write("pig_dec_float.c3d", c3d(85, True))
write("pig_mips_int.c3d", c3d(86, False, analog=3))

bad = "../bad/c3d/"
good = c3d(84, True)
write(bad + "empty.c3d", b"")
write(bad + "short_header.c3d", good[:300])
write(bad + "not_c3d.c3d", b"\x02\x51" + good[2:])
write(bad + "parameters_beyond_end.c3d", bytes([200]) + good[1:1024])
write(bad + "unknown_processor.c3d", good[:512 + 3] + bytes([99]) + good[512 + 4:])
write(bad + "truncated_frames.c3d", c3d(84, True, declared=400))
write(bad + "no_complete_frame.c3d", c3d(84, True, truncate=512 * 2 + 100))
write(bad + "zero_rate.c3d", c3d(84, True, rate=0.0))
write(bad + "nan_rate.c3d", c3d(84, True, rate=float("nan")))
write(bad + "zero_scale.c3d", c3d(84, False, scale=0.0))
write(bad + "unknown_units.c3d", c3d(84, True, units="furlong"))
write(bad + "last_before_first.c3d",
      good[:6] + struct.pack("<HH", 9, 2) + good[10:])
# A parameter whose dimensions claim more values than the file holds.
overrun = bytearray(good)
at = good.index(b"LABELS") + 6 + 2 + 2
overrun[at] = 255
overrun[at + 1] = 255
write(bad + "parameter_overrun.c3d", bytes(overrun[:1100]))
write(bad + "garbage.c3d", bytes([2, 0x50]) + bytes(range(256)) * 8)
