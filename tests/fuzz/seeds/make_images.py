#!/usr/bin/python3
"""Writes the committed image seeds of fuzz_image: tiny grey images in each
format the folder reader takes, each file prefixed by the byte that picks its
extension in image_fuzzer.cc (0 png, 1 tif, 2 bmp, 3 pgm). Run from this folder."""
import struct
import zlib

W, H = 8, 6
pix8 = bytes((x * 30 + y * 5) % 256 for y in range(H) for x in range(W))
pix16 = b"".join(struct.pack(">H", (x * 4000 + y * 300) % 65536) for y in range(H) for x in range(W))


def png(depth, pixels, rowbytes):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    raw = b"".join(b"\0" + pixels[r * rowbytes:(r + 1) * rowbytes] for r in range(H))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, depth, 0, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def tif():
    entries = [(256, 3, 1, W), (257, 3, 1, H), (258, 3, 1, 8), (259, 3, 1, 1), (262, 3, 1, 1),
               (273, 4, 1, 8), (277, 3, 1, 1), (278, 3, 1, H), (279, 4, 1, len(pix8))]
    ifd_at = 8 + len(pix8)
    out = b"II*\0" + struct.pack("<I", ifd_at) + pix8 + struct.pack("<H", len(entries))
    for tag, typ, count, value in entries:
        out += struct.pack("<HHI", tag, typ, count) + (struct.pack("<HH", value, 0) if typ == 3 else struct.pack("<I", value))
    return out + b"\0\0\0\0"


def bmp():
    row = (W + 3) // 4 * 4
    palette = b"".join(bytes((i, i, i, 0)) for i in range(256))
    data = b"".join(pix8[(H - 1 - r) * W:(H - r) * W] + b"\0" * (row - W) for r in range(H))
    offset = 14 + 40 + len(palette)
    return (b"BM" + struct.pack("<IHHI", offset + len(data), 0, 0, offset) +
            struct.pack("<IiiHHIIiiII", 40, W, H, 1, 8, 0, len(data), 2835, 2835, 256, 0) + palette + data)


seeds = {"png8": (0, png(8, pix8, W)), "png16": (0, png(16, pix16, 2 * W)), "tif": (1, tif()),
         "bmp": (2, bmp()), "pgm": (3, b"P5\n%d %d\n255\n" % (W, H) + pix8)}
for name, (ext, body) in seeds.items():
    with open("image/" + name, "wb") as f:
        f.write(bytes([ext]) + body)
