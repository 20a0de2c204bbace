#!/usr/bin/env python3
"""Turns LAZ files into inputs of fuzz_laz_chunks (fuzz/fuzz_targets.h): the LAS header is replaced by
u16 record length, u32 point count, u16 VLR length, u32 point data offset and the laszip VLR payload,
followed by the point data from its chunk-table offset to the first EVLR or the end of the file.
    python3 fuzz/laz_chunks_seed.py OUT_DIR FILE.laz...
"""
import os
import struct
import sys


def convert(data):
    header_size, point_offset, vlr_count = struct.unpack_from("<HII", data, 94)
    record_length, legacy_count = struct.unpack_from("<HI", data, 105)
    minor = data[25]
    count, end = legacy_count, len(data)
    if minor >= 4:
        evlr_start, evlr_count, count = struct.unpack_from("<QIQ", data, 235)
        if evlr_count > 0:
            end = evlr_start
    at, payload = header_size, None
    for _ in range(vlr_count):
        user = data[at + 2:at + 18].rstrip(b"\0")
        record_id, length = struct.unpack_from("<HH", data, at + 18)
        if user == b"laszip encoded" and record_id == 22204:
            payload = data[at + 54:at + 54 + length]
        at += 54 + length
    if payload is None or count >= 1 << 20:
        return None
    return struct.pack("<HIHI", record_length, count, len(payload), point_offset) + payload + data[point_offset:end]


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    for path in sys.argv[2:]:
        with open(path, "rb") as f:
            seed = convert(f.read())
        if seed is not None:
            with open(os.path.join(out, os.path.basename(path) + ".chunks"), "wb") as f:
                f.write(seed)


if __name__ == "__main__":
    main()
