#!/usr/bin/env python3
"""Cross-check the edrf-can codec against Python cantools, using the same dbc/edrf.dbc.

Both directions, byte for byte, for every message in the DBC:
  1. cantools encodes frames from random raw signal values; the codec (examples/codec_io.rs)
     decodes them and must report the same raw and physical values, and its Repr must
     re-emit the same signal bits;
  2. the codec encodes frames from random raw values; they must equal cantools' encoding byte
     for byte, and cantools must decode them to the same raw values;
  3. the codec's E2E encoders emit frames whose CRC-8 SAE J1850 (computed here, independently)
     and alive counter are right, and which cantools decodes.

Exits non-zero on any mismatch; prints one summary line with the counts.
Usage: cantools_check.py [--frames N] [--seed S]
"""
import argparse
import os
import random
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CRATE = os.path.dirname(HERE)
DBC = os.path.join(CRATE, "dbc", "edrf.dbc")
E2E_DATA_IDS = {"EDRF_Warning": 0x5E0A, "EDRF_Status": 0x5E1B, "EDRF_Steering": 0x3E0C}


def pip_install_cantools():
    """Installs cantools from PyPI; Debian's Python needs --break-system-packages."""
    base = [sys.executable, "-m", "pip", "install", "--quiet", "cantools"]
    if subprocess.call(base) != 0:
        subprocess.check_call(base + ["--break-system-packages"])


def ensure_cantools():
    try:
        import cantools  # noqa: F401
    except ImportError:
        pip_install_cantools()
    import cantools
    return cantools


def crc8_j1850(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def run_codec(lines):
    cmd = ["cargo", "run", "-q", "-p", "edrf-can", "--features", "std", "--example", "codec_io"]
    res = subprocess.run(cmd, input="\n".join(lines) + "\n", capture_output=True, text=True,
                         cwd=CRATE, check=False)
    if res.returncode != 0:
        sys.stderr.write(res.stderr)
        sys.exit(f"codec_io failed with status {res.returncode}")
    out = res.stdout.splitlines()
    if len(out) != len(lines):
        sys.exit(f"codec_io answered {len(out)} lines for {len(lines)} commands")
    return out


def random_raw(rng, msg):
    return {s.name: rng.randrange(1 << s.length) for s in msg.signals}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--frames", type=int, default=300, help="frames per message and direction")
    ap.add_argument("--seed", type=int, default=408)
    args = ap.parse_args()
    cantools = ensure_cantools()
    db = cantools.database.load_file(DBC)
    rng = random.Random(args.seed)
    mismatches = []

    # 1 and 2: one batch of commands for the codec.
    cases, lines = [], []
    for msg in db.messages:
        for _ in range(args.frames):
            raw = random_raw(rng, msg)
            data = msg.encode(raw, scaling=False, strict=False, padding=False)
            cases.append(("dec", msg, raw, data))
            lines.append(f"dec {msg.frame_id:X} {data.hex().upper()}")
            raw2 = random_raw(rng, msg)
            data2 = msg.encode(raw2, scaling=False, strict=False, padding=False)
            cases.append(("enc", msg, raw2, data2))
            lines.append(f"enc {msg.name} " + " ".join(f"{k}={v}" for k, v in raw2.items()))
    for (kind, msg, raw, data), ans in zip(cases, run_codec(lines)):
        words = ans.split()
        if not words or words[0] != "ok":
            mismatches.append(f"{kind} {msg.name}: codec said {ans!r}")
            continue
        if kind == "dec":
            pairs = dict(w.split("=", 1) for w in words[3:])
            got = {k: int(v.split(":")[0]) for k, v in pairs.items()}
            phys = msg.decode(data, scaling=True, decode_choices=False)
            for k, v in pairs.items():
                codec_phys = float(v.split(":")[1])
                sig = msg.get_signal_by_name(k)
                tol = 1e-6 * max(1.0, abs(phys[k])) + abs(sig.scale) * 1e-3
                if abs(codec_phys - phys[k]) > tol:
                    mismatches.append(f"dec {msg.name} {data.hex()}: {k} physical "
                                      f"{codec_phys} != cantools {phys[k]}")
            if words[1] != msg.name:
                mismatches.append(f"dec {data.hex()}: codec named it {words[1]}, DBC {msg.name}")
            if got != raw:
                mismatches.append(f"dec {msg.name} {data.hex()}: codec {got} != cantools {raw}")
            if words[2] != "rt=1":
                mismatches.append(f"dec {msg.name} {data.hex()}: Repr parse/emit changed bits")
        else:
            codec_bytes = bytes.fromhex(words[1])
            if codec_bytes != bytes(data):
                mismatches.append(f"enc {msg.name} {raw}: codec {codec_bytes.hex()} != "
                                  f"cantools {bytes(data).hex()}")
            back = msg.decode(codec_bytes, scaling=False, decode_choices=False)
            if dict(back) != raw:
                mismatches.append(f"enc {msg.name}: cantools decoded {dict(back)} != {raw}")

    # 3: E2E frames from the codec's encoders.
    e2e_frames = 0
    names = list(E2E_DATA_IDS)
    answers = run_codec([f"e2e {n} 40 {args.seed + i}" for i, n in enumerate(names)])
    for name, ans in zip(names, answers):
        words = ans.split()
        if not words or words[0] != "ok":
            mismatches.append(f"e2e {name}: codec said {ans!r}")
            continue
        msg = db.get_message_by_name(name)
        data_id = E2E_DATA_IDS[name]
        for i, h in enumerate(words[1:]):
            b = bytes.fromhex(h)
            e2e_frames += 1
            crc = crc8_j1850(bytes([data_id & 0xFF, data_id >> 8]) + b[1:])
            dec = msg.decode(b, scaling=False, decode_choices=False)
            if b[0] != crc or dec[f"{name}_CRC"] != crc:
                mismatches.append(f"e2e {name} frame {i}: CRC {b[0]:#04x}, expected {crc:#04x}")
            if dec[f"{name}_AliveCounter"] != i % 16:
                mismatches.append(f"e2e {name} frame {i}: counter "
                                  f"{dec[f'{name}_AliveCounter']}, expected {i % 16}")

    decoded = sum(1 for c in cases if c[0] == "dec")
    encoded = len(cases) - decoded
    for m in mismatches[:20]:
        print("MISMATCH", m)
    print(f"cantools_check: {len(db.messages)} messages, {decoded} cantools frames decoded by the "
          f"codec, {encoded} codec frames checked against cantools, {e2e_frames} E2E frames, "
          f"{len(mismatches)} mismatches")
    return 1 if mismatches else 0


if __name__ == "__main__":
    sys.exit(main())
