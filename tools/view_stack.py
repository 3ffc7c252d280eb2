#!/usr/bin/python3
"""Stack views of a `scanplane view --sweep` run into one PNG for the docs.

usage: tools/view_stack.py OUT.png VIEW_0000.npy [VIEW_0003.npy ...]

Each view's .npy (linear intensity, rows = scanplanes) is toned as the sweep's
PNGs are, with one white for all of them (grey = (I / png_scale)^(1 / png_gamma), the sweep's
values, read from the first view's .json), its rows repeated by the
sweep's png_row_repeat, and the views are stacked top to bottom with a grey
rule between them.  Needs only numpy (python3-numpy) and zlib.
"""
import json
import struct
import sys
import zlib

import numpy as np


def write_png(path, grey):
    h, w = grey.shape
    raw = b"".join(b"\0" + grey[r].tobytes() for r in range(h))

    def chunk(tag, data):
        c = struct.pack(">I", len(data)) + tag + data
        return c + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    meta = json.load(open(sys.argv[2][:-4] + ".json"))
    scale, gamma = meta["png_scale"], meta["png_gamma"]
    rep = int(meta.get("png_row_repeat", 1))
    parts = []
    for p in sys.argv[2:]:
        a = np.load(p).astype(np.float64)
        g = np.clip(a / scale, 0, 1) ** (1 / gamma)
        g = np.repeat((g * 255 + 0.5).astype(np.uint8), rep, axis=0)
        if parts:
            parts.append(np.full((3, g.shape[1]), 160, np.uint8))
        parts.append(g)
    write_png(sys.argv[1], np.ascontiguousarray(np.vstack(parts)))


if __name__ == "__main__":
    main()
