#!/usr/bin/env python3
# Test helper: decodes a PNG (stdlib only: zlib and the PNG filters) and fails unless it is a real
# drawing: at least MIN_COLOURS distinct colours and MIN_INK of its pixels not white.
import struct, sys, zlib

MIN_COLOURS, MIN_INK = 8, 0.01

def pixels(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"FAIL: {path} is not a PNG")
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            if depth != 8 or colour not in (2, 6):
                sys.exit(f"FAIL: {path}: only 8-bit RGB/RGBA PNGs are read (depth {depth}, colour type {colour})")
            bpp = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride, prev, rows = zlib.decompress(idat), width * bpp, bytearray(width * bpp), []
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, bpp, rows

width, height, bpp, rows = pixels(sys.argv[1])
colours, ink = set(), 0
for r in rows[::2]:
    for x in range(0, width * bpp, bpp * 2):
        px = r[x:x + 3]
        colours.add(px)
        ink += px != b"\xff\xff\xff"
share = ink / max(1, ((height + 1) // 2) * ((width + 1) // 2))
print(f"{sys.argv[1]}: {width} x {height}, {len(colours)} colours, {100 * share:.1f}% not white")
if len(colours) < MIN_COLOURS or share < MIN_INK:
    sys.exit("FAIL: the screenshot is blank")
