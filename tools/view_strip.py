#!/usr/bin/python3
"""view_strip.py -- put eye views side by side in one PNG (docs pictures).

    /usr/bin/python3 tools/view_strip.py OUT.png VIEW.png [VIEW.png ...] [--scale S]

Reads 8-bit greyscale PNGs (the per-eye views of `scanplane render` or
`scanplane view --sweep`), scales each by S (default 0.5, box filter), and
writes them left to right with a 16-pixel grey gap.  numpy and zlib only.
"""
import struct
import sys
import zlib

import numpy as np


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG")
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour != 0 or interlace:
                sys.exit(f"{path}: only 8-bit greyscale, non-interlaced PNGs")
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(height, width + 1)
    out = np.zeros((height, width), np.int32)
    prev = np.zeros(width, np.int32)
    for y in range(height):
        f, row = raw[y, 0], raw[y, 1:].astype(np.int32)
        if f == 0:
            cur = row
        elif f == 2:
            cur = (row + prev) & 255
        else:  # Sub, Average, Paeth: sequential along the row
            cur = np.zeros(width, np.int32)
            for x in range(width):
                a = cur[x - 1] if x else 0
                b, c = prev[x], (prev[x - 1] if x else 0)
                if f == 1:
                    p = a
                elif f == 3:
                    p = (a + b) >> 1
                else:
                    pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                    p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[x] = (row[x] + p) & 255
        out[y] = cur
        prev = cur
    return out.astype(np.uint8)


def write_png(path, img):
    h, w = img.shape
    raw = b"".join(b"\x00" + img[y].tobytes() for y in range(h))

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))


def shrink(img, s):
    k = max(1, int(round(1 / s)))
    h, w = img.shape[0] // k * k, img.shape[1] // k * k
    return img[:h, :w].reshape(h // k, k, w // k, k).astype(float).mean(axis=(1, 3)).astype(np.uint8)


def main(argv):
    scale, paths = 0.5, []
    it = iter(argv[1:])
    for a in it:
        if a == "--scale":
            scale = float(next(it))
        else:
            paths.append(a)
    if len(paths) < 2:
        sys.exit(__doc__)
    views = [shrink(read_png(p), scale) for p in paths[1:]]
    h = max(v.shape[0] for v in views)
    gap = np.full((h, 16), 64, np.uint8)
    parts = []
    for v in views:
        pad = np.zeros((h, v.shape[1]), np.uint8)
        pad[:v.shape[0]] = v
        parts += [pad, gap]
    write_png(paths[0], np.hstack(parts[:-1]))


if __name__ == "__main__":
    main(sys.argv)
