#!/usr/bin/python3
"""Rewrites one log record of a flight-recorder log with one output word changed by one LSB
(CRC recomputed, so the frame stays valid): wmm-replay must name that tick and field.

  tamper.py IN OUT TICK FIELD_OFFSET      (FIELD_OFFSET: byte offset in the record payload)
"""
import struct
import sys


def crc16(data):
    c = 0xFFFF
    for b in data:
        c ^= b << 8
        for _ in range(8):
            c = ((c << 1) ^ 0x1021) if c & 0x8000 else (c << 1)
            c &= 0xFFFF
    return c


def cobs_decode(b):
    out, i = bytearray(), 0
    while i < len(b):
        code = b[i]
        i += 1
        out += b[i:i + code - 1]
        i += code - 1
        if code != 0xFF and i < len(b):
            out.append(0)
    return bytes(out)


def cobs_encode(b):
    out, block = bytearray(), bytearray()
    for x in b:
        if x == 0:
            out += bytes([len(block) + 1]) + block
            block = bytearray()
        else:
            block.append(x)
            if len(block) == 254:
                out += b"\xff" + block
                block = bytearray()
    out += bytes([len(block) + 1]) + block
    return bytes(out)


def main():
    src, dst, tick, off = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    frames = open(src, "rb").read().split(b"\0")
    done = False
    for k, f in enumerate(frames):
        if not f:
            continue
        raw = cobs_decode(f)
        if raw[1] != 9 or struct.unpack_from("<I", raw, 4)[0] != tick:
            continue
        body = bytearray(raw[:-2])
        (w,) = struct.unpack_from("<i", body, 4 + off)
        struct.pack_into("<i", body, 4 + off, w + 1)
        body += struct.pack("<H", crc16(body))
        frames[k] = cobs_encode(bytes(body))
        done = True
        break
    if not done:
        sys.exit("tamper: no record of tick %d" % tick)
    open(dst, "wb").write(b"\0".join(frames))


if __name__ == "__main__":
    main()
