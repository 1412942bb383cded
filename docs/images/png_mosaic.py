# Grey PNG mosaic with box downscaling, zlib only (for the docs images).
# usage: png_mosaic.py OUT SCALE IN.png...
import struct, sys, zlib
def read(path):
    d = open(path, 'rb').read(); assert d[:8] == b'\x89PNG\r\n\x1a\n'
    pos, idat = 8, b''
    while pos < len(d):
        n, = struct.unpack('>I', d[pos:pos+4]); t = d[pos+4:pos+8]; c = d[pos+8:pos+8+n]; pos += 12 + n
        if t == b'IHDR': w, h, bd, ct = struct.unpack('>IIBB', c[:10]); assert bd == 8 and ct == 0
        elif t == b'IDAT': idat += c
    raw = zlib.decompress(idat); rows = []; prev = bytearray(w); i = 0
    for y in range(h):
        f = raw[i]; line = bytearray(raw[i+1:i+1+w]); i += 1 + w
        for x in range(w):
            a = line[x-1] if x else 0; b = prev[x]; cc = prev[x-1] if x else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - cc; pa, pb, pc = abs(p-a), abs(p-b), abs(p-cc)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else cc)) & 255
        rows.append(line); prev = line
    return w, h, rows
def write(path, w, h, rows):
    raw = b''.join(b'\x00' + bytes(r) for r in rows)
    chunk = lambda t, c: struct.pack('>I', len(c)) + t + c + struct.pack('>I', zlib.crc32(t + c) & 0xffffffff)
    open(path, 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 0, 0, 0, 0)) + chunk(b'IDAT', zlib.compress(raw, 9)) + chunk(b'IEND', b''))
out, s = sys.argv[1], int(sys.argv[2]); imgs = [read(p) for p in sys.argv[3:]]
H = max(h for _, h, _ in imgs) // s; tiles = []
for w, h, rows in imgs:
    sw, sh = w // s, h // s
    t = [bytearray(sw) for _ in range(H)]
    for y in range(sh):
        for x in range(sw):
            t[y][x] = sum(rows[y*s+j][x*s+i] for j in range(s) for i in range(s)) // (s*s)
    tiles.append((sw, t))
W = sum(sw for sw, _ in tiles) + 4 * (len(tiles) - 1)
rows = []
for y in range(H):
    r = bytearray()
    for k, (sw, t) in enumerate(tiles):
        if k: r += bytes([255]) * 4
        r += t[y]
    rows.append(r)
write(out, W, H, rows)
