#!/usr/bin/env python3
"""Whether EXR plates have the same pixels, bit for bit, in every channel: exr_same.py A B
[A B ...], exit 0 when every pair is identical, 1 when one differs (naming where), 2 when a
file cannot be compared here (not a single-part scanline EXR, or a compression other than
none, RLE, ZIPS and ZIP). Standard library only, and fast: it compares the decompressed line
blocks, which for RLE and ZIP are a reversible reordering of the raw pixel bytes, so equal
blocks are equal pixels and the other way round (plates of different compressions are
compared as whole raw images, slowly). The headers' metadata (render time, ...) is ignored;
the channels, their types and the windows must match.
"""

import struct
import sys
import zlib

TYPE_BYTES = {0: 4, 1: 2, 2: 4}  # UINT, HALF, FLOAT
LINES = {0: 1, 1: 1, 2: 1, 3: 16}  # NONE, RLE, ZIPS, ZIP


class Unsupported(Exception):
    pass


def read(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] != b"\x76\x2f\x31\x01" or struct.unpack_from("<I", data, 4)[0] & 0x1A00:
        raise Unsupported(f"{path}: not a single-part scanline EXR")
    pos, attrs = 8, {}
    while True:
        end = data.index(b"\0", pos)
        name = data[pos:end].decode("latin-1")
        pos = end + 1
        if not name:
            break
        end = data.index(b"\0", pos)
        size = struct.unpack_from("<i", data, end + 1)[0]
        pos = end + 5
        attrs[name] = data[pos:pos + size]
        pos += size
    compression = attrs["compression"][0]
    if compression not in LINES:
        raise Unsupported(f"{path}: compression {compression} (only none, RLE, ZIPS and ZIP are read here)")
    x0, y0, x1, y1 = struct.unpack("<4i", attrs["dataWindow"])
    channels, cl = [], attrs["channels"]
    at = 0
    while cl[at] != 0:
        end = cl.index(b"\0", at)
        kind, _, _, xs, ys = struct.unpack_from("<iB3sii", cl, end + 1)
        if xs != 1 or ys != 1:
            raise Unsupported(f"{path}: subsampled channels")
        channels.append((cl[at:end].decode("latin-1"), kind))
        at = end + 1 + 16
    width, height, lines = x1 - x0 + 1, y1 - y0 + 1, LINES[compression]
    line_bytes = width * sum(TYPE_BYTES[k] for _, k in channels)
    count = (height + lines - 1) // lines
    blocks = []
    for i, offset in enumerate(struct.unpack_from(f"<{count}Q", data, pos)):
        y, size = struct.unpack_from("<ii", data, offset)
        payload = data[offset + 8:offset + 8 + size]
        raw_size = line_bytes * min(lines, y1 + 1 - y)
        # OpenEXR stores a block raw when compressing does not make it smaller
        if compression == 0 or size == raw_size:
            blocks.append(("raw", payload))
        else:
            blocks.append(("zip", unrle(payload) if compression == 1 else zlib.decompress(payload)))
    return {"channels": channels, "windows": (attrs["displayWindow"], attrs["dataWindow"]), "blocks": blocks}


def unrle(packed):
    """OpenEXR's run-length code undone (ImfRle.cpp): a count byte c < 0 copies -c bytes, c >= 0
    repeats the next byte c + 1 times; what it gives is ZIP's reordering of the pixel bytes."""
    out, i = bytearray(), 0
    while i < len(packed):
        c = packed[i] - 256 if packed[i] > 127 else packed[i]
        if c < 0:
            out += packed[i + 1:i + 1 - c]
            i += 1 - c
        else:
            out += packed[i + 1:i + 2] * (c + 1)
            i += 2
    return bytes(out)


def raw_of(zipped):
    """ZIP's (and RLE's) reordering undone: the predictor (deltas + 128), then the two
    interleaved halves."""
    t = bytearray(zipped)
    for i in range(1, len(t)):
        t[i] = (t[i - 1] + t[i] - 128) & 0xFF
    half = (len(t) + 1) // 2
    out = bytearray(len(t))
    out[0::2], out[1::2] = t[:half], t[half:]
    return bytes(out)


def same(a_path, b_path):
    a, b = read(a_path), read(b_path)
    if a["channels"] != b["channels"]:
        return f"channels differ: {a['channels']} against {b['channels']}"
    if a["windows"] != b["windows"]:
        return "display or data windows differ"
    if len(a["blocks"]) == len(b["blocks"]):
        # the same line blocks (the same compression's): compared as they are, undoing ZIP's
        # reordering only where one file stored a block raw
        for i, ((ka, pa), (kb, pb)) in enumerate(zip(a["blocks"], b["blocks"])):
            if ka != kb:
                pa, pb = (raw_of(pa) if ka == "zip" else pa), (raw_of(pb) if kb == "zip" else pb)
            if pa != pb:
                return f"pixels differ in line block {i}"
        return None
    # other compressions: the whole raw image (slow, the reordering undone in Python)
    whole = [b"".join(raw_of(p) if k == "zip" else p for k, p in f["blocks"]) for f in (a, b)]
    return None if whole[0] == whole[1] else "pixels differ"


def main(paths):
    if len(paths) < 2 or len(paths) % 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    status = 0
    for a, b in zip(paths[0::2], paths[1::2]):
        try:
            why = same(a, b)
        except Unsupported as e:
            print(f"exr_same: cannot compare: {e}", file=sys.stderr)
            return 2
        except (OSError, ValueError, KeyError, IndexError, struct.error, zlib.error) as e:
            print(f"exr_same: {a} or {b} does not read: {e}", file=sys.stderr)
            return 2
        if why:
            print(f"exr_same: {b} is not {a}: {why}")
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
