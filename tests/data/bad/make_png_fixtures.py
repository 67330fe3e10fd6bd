#!/usr/bin/env python3
"""Writes the small PNG fixtures of this folder (run from anywhere; output is deterministic).

grey16_4x3.png      valid 16-bit greyscale, 4x3, depth (row * 4 + col + 1) * 1000 mm
grey16_adam7_5x4.png valid 16-bit greyscale, 5x4, Adam7-interlaced, depth row * 5 + col + 100
grey8_4x3.png       8-bit greyscale (unsupported bit depth)
rgb16_4x3.png       16-bit RGB (unsupported colour type)
truncated_4x3.png   grey16_4x3.png cut inside its image data
not_a_png.png       text with a .png name
"""
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def png(width, height, bit_depth, colour_type, raw_rows, interlace=0):
    header = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, interlace)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) +
            chunk(b"IDAT", zlib.compress(raw_rows, 9)) + chunk(b"IEND", b""))


def rows16(values, width, height):
    out = b""
    for y in range(height):
        out += b"\x00" + b"".join(struct.pack(">H", values[y][x]) for x in range(width))
    return out


def adam7_rows16(values, width, height):
    passes = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4),
              (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2)]
    out = b""
    for x0, y0, dx, dy in passes:
        xs = list(range(x0, width, dx))
        if not xs:
            continue
        for y in range(y0, height, dy):
            out += b"\x00" + b"".join(struct.pack(">H", values[y][x]) for x in xs)
    return out


def write(name, data):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


grey = [[(y * 4 + x + 1) * 1000 for x in range(4)] for y in range(3)]
valid = png(4, 3, 16, 0, rows16(grey, 4, 3))
write("grey16_4x3.png", valid)
interlaced = [[y * 5 + x + 100 for x in range(5)] for y in range(4)]
write("grey16_adam7_5x4.png", png(5, 4, 16, 0, adam7_rows16(interlaced, 5, 4), interlace=1))
write("grey8_4x3.png", png(4, 3, 8, 0, b"".join(b"\x00" + bytes(range(y * 4, y * 4 + 4))
                                                for y in range(3))))
rgb = b"".join(b"\x00" + b"".join(struct.pack(">HHH", 1, 2, 3) for _ in range(4)) for _ in range(3))
write("rgb16_4x3.png", png(4, 3, 16, 2, rgb))
idat_start = valid.index(b"IDAT") + 4
write("truncated_4x3.png", valid[:idat_start + 10])
write("not_a_png.png", b"this is not a PNG image\n")
