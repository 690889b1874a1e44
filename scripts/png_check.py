#!/usr/bin/env python3
"""Checks browser screenshots for scripts/html-smoke.sh, with the standard library only.

usage: png_check.py STILL.png [PLAYED.png]

STILL (and PLAYED) must not be blank: enough distinct colours and enough pixels that differ
from the background (the most common colour). When PLAYED is given, it must differ from STILL
(the animation moved). Exit status 0 on success, 1 on failure, 2 on unreadable input.
"""

import struct
import sys
import zlib
from collections import Counter

MIN_COLOURS = 16
MIN_INK = 0.02  # fraction of pixels that are not background
MIN_CHANGE = 0.0005  # fraction of pixels that changed between the two shots


def read_png(path):
    """Returns (width, height, rows) with rows as lists of pixel tuples."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG file")
    pos, idat, header = 8, [], None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind = data[pos + 4 : pos + 8]
        body = data[pos + 8 : pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    if header is None:
        raise ValueError(f"{path}: no IHDR chunk")
    width, height, depth, colour, _, _, interlace = header
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(colour)
    if depth != 8 or channels is None or interlace != 0:
        raise ValueError(f"{path}: unsupported PNG (depth {depth}, colour type {colour})")
    raw = zlib.decompress(b"".join(idat))
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind = raw[start]
        line = bytearray(raw[start + 1 : start + 1 + stride])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 0xFF
            elif kind == 2:
                line[i] = (line[i] + b) & 0xFF
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 0xFF
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 0xFF
        rows.append([bytes(line[x : x + channels]) for x in range(0, stride, channels)])
        prev = line
    return width, height, rows


def check_not_blank(path):
    width, height, rows = read_png(path)
    counts = Counter(px for row in rows for px in row)
    total = width * height
    background, bg_count = counts.most_common(1)[0]
    ink = 1.0 - bg_count / total
    ok = len(counts) >= MIN_COLOURS and ink >= MIN_INK
    print(
        f"{path}: {width}x{height}, {len(counts)} colours, "
        f"{ink:.1%} non-background -> {'ok' if ok else 'BLANK'}"
    )
    return ok, rows


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        ok, still = check_not_blank(argv[1])
        if len(argv) == 3:
            ok2, played = check_not_blank(argv[2])
            ok = ok and ok2
            if len(still) != len(played) or len(still[0]) != len(played[0]):
                print("screenshots differ in size")
                return 1
            changed = sum(a != b for ra, rb in zip(still, played) for a, b in zip(ra, rb))
            fraction = changed / (len(still) * len(still[0]))
            moved = fraction >= MIN_CHANGE
            print(f"animation changed {fraction:.2%} of the pixels -> {'ok' if moved else 'STILL'}")
            ok = ok and moved
    except (OSError, ValueError, zlib.error) as err:
        print(f"cannot read screenshot: {err}", file=sys.stderr)
        return 2
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
