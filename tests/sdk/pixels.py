#!/usr/bin/env python3
"""Checks pixels of a PNG that `atoll render` wrote (8-bit RGB or RGBA, not interlaced): each
X,Y=R,G,B argument is a pixel, counted from the top left, and the 8-bit colour it must have.
    pixels.py IMAGE.png X,Y=R,G,B..."""
import struct, sys, zlib


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG file")
    pos, header, idat = 8, None, b""
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, color_type, _, _, interlace = header
    channels = {2: 3, 6: 4}.get(color_type)
    if depth != 8 or not channels or interlace:
        sys.exit(f"{path}: {depth}-bit, colour type {color_type}, interlace {interlace}; "
                 "this checker reads 8-bit RGB or RGBA without interlacing")
    raw, stride, rows = zlib.decompress(idat), width * channels, []
    previous = bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for x in range(stride):  # undo the row's filter (PNG spec, section 9)
            a = line[x - channels] if x >= channels else 0
            b = previous[x]
            c = previous[x - channels] if x >= channels else 0
            if kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                predictor = a if pa <= pb and pa <= pc else b if pb <= pc else c
            else:
                predictor = (0, a, b, (a + b) // 2)[kind]
            line[x] = (line[x] + predictor) & 255
        rows.append(line)
        previous = line
    return width, height, channels, rows


path, checks = sys.argv[1], sys.argv[2:]
width, height, channels, rows = read_png(path)
failures = []
for check in checks:
    where, want = check.split("=")
    x, y = map(int, where.split(","))
    want = tuple(map(int, want.split(",")))
    if not (0 <= x < width and 0 <= y < height):
        sys.exit(f"{path}: pixel ({x}, {y}) is outside the {width}x{height} image")
    got = tuple(rows[y][x * channels:x * channels + 3])
    if got != want:
        failures.append(f"pixel ({x}, {y}) is {got}, expected {want}")
if failures:
    sys.exit(f"{path}: " + "; ".join(failures))
print(f"{path}: {len(checks)} pixels as expected")
