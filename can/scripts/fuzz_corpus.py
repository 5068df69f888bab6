#!/usr/bin/env python3
"""Writes the seed corpus of the decode_assemble fuzz target (can/fuzz) from candump logs
(default: the fixtures' logs, the first frames of each) and the ARS408 test vectors.

Input format of the target, per frame: flags(1) id(2, or 4 when extended) dlc(1) data dt_ms(1).
Flags: bit 0 extended, bit 1 remote, bit 2 error frame, bits 3..5 sensor ID, bit 6 quality
expected, bit 7 extended expected (bits 3..7 are read from the first frame only).
Usage: fuzz_corpus.py [--frames N] [LOG ...]
"""
import argparse
import glob
import os
import re

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
OUT = os.path.join(os.path.dirname(HERE), "fuzz", "corpus", "decode_assemble")
LINE = re.compile(r"\((\d+\.\d+)\)\s+\S+\s+([0-9A-Fa-f]+)#(R?)([0-9A-Fa-f]*)")
CAN_ERR_FLAG = 0x20000000


def encode(frames, config_flags):
    out = bytearray()
    last = None
    for i, (t, can_id, remote, data) in enumerate(frames):
        extended = len(can_id) > 3
        raw = int(can_id, 16)
        flags = (config_flags if i == 0 else 0)
        if raw & CAN_ERR_FLAG:
            flags |= 4 | 1
            raw &= 0x1FFFFFFF
        elif extended:
            flags |= 1
        if remote:
            flags |= 2
        dt = 0 if last is None else min(255, int(round((t - last) * 1000)))
        last = t
        out.append(flags)
        out += raw.to_bytes(4 if flags & 1 else 2, "big")
        out.append(len(data))
        out += data
        out.append(dt)
    return bytes(out)


def read_log(path, limit):
    frames = []
    with open(path) as f:
        for line in f:
            m = LINE.match(line.strip())
            if not m:
                continue
            frames.append((float(m.group(1)), m.group(2), bool(m.group(3)),
                           bytes.fromhex(m.group(4))))
            if len(frames) >= limit:
                break
    return frames


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("logs", nargs="*")
    args = ap.parse_args()
    logs = args.logs or sorted(glob.glob(os.path.join(ROOT, "fixtures", "**", "*.log"),
                                         recursive=True))
    os.makedirs(OUT, exist_ok=True)
    # Quality and extended expected: what the fixtures' radar sends.
    both = 0x40 | 0x80
    written = 0
    for log in logs:
        frames = read_log(log, args.frames)
        if frames:
            name = os.path.splitext(os.path.basename(log))[0]
            with open(os.path.join(OUT, name), "wb") as f:
                f.write(encode(frames, both))
            written += 1
    vectors = [(0.0, "60A", False, bytes.fromhex("01123410")),
               (0.001, "60B", False, bytes.fromhex("0752D3F97AE04289")),
               (0.002, "60D", False, bytes.fromhex("076A518171C01709"))]
    with open(os.path.join(OUT, "ars408_vectors"), "wb") as f:
        f.write(encode(vectors, 0x80))
    print(f"fuzz_corpus: {written} logs and the ARS408 vectors written to {OUT}")


if __name__ == "__main__":
    main()
