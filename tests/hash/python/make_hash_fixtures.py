#!/usr/bin/python3
"""Writes the PNG fixtures of tests/hash/fixtures/ and their expected hashes (expected.json,
and the same in expected.tsv for the C++ tests).

Images are made to be hard for a re-implementation of imagehash: gradients, noise, constant and
mirror-symmetric images (whose DCT coefficients are zero up to rounding, so phash depends on the
exact floating-point operations), ties with the mean, odd and tiny sizes, every PNG colour type
and bit depth, tRNS, and Adam7 interlacing.

The PNGs are encoded here by hand (zlib + chunks) so that every format can be produced; Pillow
only decodes them, as a user's `Image.open(file)` would. Expected values:
  sha256  of the RGBA8 pixels (top row first) as defined independently below (16-bit samples
          keep their high byte, low-depth grey is scaled to 0..255, tRNS gives alpha 0);
  hash8 / hash16: str() of imagehash_ref.average_hash / dhash / phash of Image.open(file) with
          hash_size 8 and 16 (the reference is imagehash 4.3.2 on Debian's Pillow 9.4).
Run with Debian's python: /usr/bin/python3 tests/hash/python/make_hash_fixtures.py
"""

import hashlib
import json
import os
import struct
import sys
import zlib

import numpy as np
import PIL
from PIL import Image, ImageDraw

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import imagehash_ref  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.normpath(os.path.join(HERE, '..', 'fixtures'))

CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}
ADAM7 = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2)]


def chunk(kind, data):
    body = kind + data
    return struct.pack('>I', len(data)) + body + struct.pack('>I', zlib.crc32(body) & 0xffffffff)


def pack_row(row, depth):
    """One row of samples (1-D, channels interleaved) as PNG bytes at `depth` bits."""
    if depth == 16:
        return row.astype('>u2').tobytes()
    if depth == 8:
        return row.astype(np.uint8).tobytes()
    per_byte = 8 // depth
    padded = np.zeros(-(-len(row) // per_byte) * per_byte, dtype=np.uint8)
    padded[:len(row)] = row
    padded = padded.reshape(-1, per_byte)
    out = np.zeros(len(padded), dtype=np.uint8)
    for i in range(per_byte):
        out |= (padded[:, i] << (8 - depth * (i + 1))).astype(np.uint8)
    return out.tobytes()


def encode_png(samples, depth, color_type, palette=None, trns=None, interlace=False):
    """PNG bytes for samples of shape (h, w, channels), filter 0 on every row."""
    h, w, _ = samples.shape
    raw = bytearray()
    passes = ADAM7 if interlace else [(0, 0, 1, 1)]
    for x0, y0, dx, dy in passes:
        sub = samples[y0::dy, x0::dx]
        if sub.shape[0] == 0 or sub.shape[1] == 0:
            continue
        for row in sub:
            raw += b'\x00' + pack_row(row.reshape(-1), depth)
    png = b'\x89PNG\r\n\x1a\n'
    png += chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, depth, color_type, 0, 0, 1 if interlace else 0))
    if palette is not None:
        png += chunk(b'PLTE', bytes(np.asarray(palette, dtype=np.uint8).reshape(-1)))
    if trns is not None:
        png += chunk(b'tRNS', trns)
    png += chunk(b'IDAT', zlib.compress(bytes(raw), 9))
    png += chunk(b'IEND', b'')
    return png


def expected_rgba8(samples, depth, color_type, palette=None, trns_value=None, trns_alpha=None):
    """The RGBA8 pixels cardan must decode, by definition (independent of libpng and Pillow)."""
    s = samples.astype(np.int64)
    h, w, _ = s.shape
    if color_type == 3:
        pal = np.asarray(palette, dtype=np.int64)
        rgb = pal[s[:, :, 0]]
        alpha = np.full((h, w), 255, dtype=np.int64)
        if trns_alpha is not None:
            table = np.full(len(pal), 255, dtype=np.int64)
            table[:len(trns_alpha)] = trns_alpha
            alpha = table[s[:, :, 0]]
        return np.dstack([rgb, alpha]).astype(np.uint8)

    def to8(v):
        if depth == 16:
            return v >> 8
        return v * 255 // ((1 << depth) - 1)

    if color_type in (0, 4):
        g = to8(s[:, :, 0])
        rgb = np.dstack([g, g, g])
    else:
        rgb = to8(s[:, :, :3])
    if color_type in (4, 6):
        alpha = to8(s[:, :, -1])
    else:
        alpha = np.full((h, w), 255, dtype=np.int64)
        if trns_value is not None:
            match = np.all(s[:, :, :CHANNELS[color_type]] == np.asarray(trns_value), axis=2)
            alpha[match] = 0
    return np.dstack([rgb, alpha]).astype(np.uint8)


def render_like(w, h, t):
    """A frame resembling a cardan render: dark gradient background, links, joints, trail."""
    y, x = np.mgrid[0:h, 0:w]
    bg = np.dstack([20 + 30 * y / h, 24 + 30 * y / h, 40 + 50 * y / h]).astype(np.uint8)
    im = Image.fromarray(bg, 'RGB')
    d = ImageDraw.Draw(im)
    px, py = w * 0.5, h * 0.2
    for i, (ang, length) in enumerate([(0.3 + t, 0.3), (1.1 - 2 * t, 0.25), (2.0 + t, 0.2)]):
        qx, qy = px + length * h * np.sin(ang), py + length * h * np.cos(ang)
        d.line([(px, py), (qx, qy)], fill=(200, 180 - 40 * i, 90 + 60 * i), width=max(2, h // 60))
        r = max(2, h // 50)
        d.ellipse([qx - r, qy - r, qx + r, qy + r], fill=(240, 240, 240))
        px, py = qx, qy
    for k in range(40):
        a = 0.1 * k + t
        d.point((w * 0.5 + 0.3 * w * np.sin(a), h * 0.6 + 0.2 * h * np.sin(2 * a)), fill=(90, 200, 255))
    return np.asarray(im)


def make_images():
    rng = np.random.default_rng(20261213)
    imgs = []  # (name, samples(h,w,c), depth, color_type, extra)

    def add(name, samples, depth, color_type, **extra):
        if samples.ndim == 2:
            samples = samples[:, :, None]
        imgs.append((name, samples, depth, color_type, extra))

    y, x = np.mgrid[0:48, 0:64]
    add('gradient_h_rgb_64x48', np.dstack([x * 4, x * 4, x * 4]), 8, 2)
    y, x = np.mgrid[0:131, 0:257]
    add('gradient_diag_rgb_257x131', np.dstack([(x + y) % 256, (2 * x) % 256, (255 - y) % 256]), 8, 2)
    add('noise_rgb_97x61', rng.integers(0, 256, (61, 97, 3)), 8, 2)
    add('noise_gray_200x150', rng.integers(0, 256, (150, 200)), 8, 0)
    add('noise_rgba_40x30', rng.integers(0, 256, (30, 40, 4)), 8, 6)
    add('const_gray_32x32', np.full((32, 32), 128), 8, 0)
    add('const_gray_64x64', np.full((64, 64), 77), 8, 0)
    add('const_rgb_50x40', np.dstack([np.full((40, 50), v) for v in (10, 200, 90)]), 8, 2)
    # Mirror-symmetric: the odd DCT columns vanish except for rounding.
    half = rng.integers(0, 256, (32, 16))
    add('mirror_gray_32x32', np.hstack([half, half[:, ::-1]]), 8, 0)
    half = rng.integers(0, 256, (64, 32))
    add('mirror_gray_64x64', np.hstack([half, half[:, ::-1]]), 8, 0)
    quarter = rng.integers(0, 256, (50, 50))
    top = np.hstack([quarter, quarter[:, ::-1]])
    add('mirror2_gray_100x100', np.vstack([top, top[::-1]]), 8, 0)
    # Two levels: ahash derivable by hand (left half dark, right half bright).
    add('two_level_gray_64x64', np.hstack([np.zeros((64, 32)), np.full((64, 32), 255)]), 8, 0)
    # Ties with the mean: 8x8 and 16x16 are copied, not resampled, by resize.
    tie = np.full((8, 8), 128)
    tie[0:2, :] = 255
    tie[6:8, :] = 1
    add('mean_tie_gray_8x8', tie, 8, 0)
    tie16 = np.full((16, 16), 128)
    tie16[0:4, :] = 255
    tie16[12:16, :] = 1
    add('mean_tie_gray_16x16', tie16, 8, 0)
    near = np.full((48, 48), 100)
    near[rng.random((48, 48)) < 0.5] = 101
    add('near_tie_gray_48x48', near, 8, 0)
    # Tiny and thin.
    add('tiny_rgb_1x1', np.array([[[200, 30, 60]]]), 8, 2)
    add('tiny_gray_7x3', rng.integers(0, 256, (3, 7)), 8, 0)
    add('thin_gray_1000x3', rng.integers(0, 256, (3, 1000)), 8, 0)
    add('thin_gray_3x1000', np.tile(np.arange(1000)[:, None] * 255 // 999, (1, 3)), 8, 0)
    add('small_rgb_5x5', rng.integers(0, 256, (5, 5, 3)), 8, 2)
    # Every colour type and depth.
    add('gray1_33x17', rng.integers(0, 2, (17, 33)), 1, 0)
    add('gray2_30x20', rng.integers(0, 4, (20, 30)), 2, 0)
    add('gray4_31x21', rng.integers(0, 16, (21, 31)), 4, 0)
    g16 = (np.mgrid[0:40, 0:60][1] * 1111 + rng.integers(0, 300, (40, 60))) % 65536
    add('gray16_wide_60x40', g16, 16, 0)  # Pillow mode "I": values clipped at 255 for the hashes
    add('gray16_low_60x40', rng.integers(0, 256, (40, 60)), 16, 0)
    add('gray16_interlaced_45x35', rng.integers(0, 400, (35, 45)), 16, 0, interlace=True)
    add('rgb16_50x30', rng.integers(0, 65536, (30, 50, 3)), 16, 2)
    add('rgba16_40x24', rng.integers(0, 65536, (24, 40, 4)), 16, 6)
    add('la8_36x28', rng.integers(0, 256, (28, 36, 2)), 8, 4)
    add('la16_36x28', rng.integers(0, 65536, (28, 36, 2)), 16, 4)
    pal = rng.integers(0, 256, (16, 3))
    add('palette4_trns_40x40', rng.integers(0, 16, (40, 40)), 4, 3, palette=pal,
        trns_alpha=[0, 128, 255, 64])
    pal = rng.integers(0, 256, (256, 3))
    add('palette8_70x50', rng.integers(0, 256, (50, 70)), 8, 3, palette=pal)
    add('palette1_20x20', rng.integers(0, 2, (20, 20)), 1, 3, palette=[[255, 0, 0], [0, 0, 255]])
    add('gray_trns_30x30', rng.integers(0, 4, (30, 30)) * 60, 8, 0, trns_value=[60])
    rgb = rng.integers(0, 3, (30, 30, 3)) * 100
    add('rgb_trns_30x30', rgb, 8, 2, trns_value=[100, 100, 100])
    add('rgb_interlaced_67x43', rng.integers(0, 256, (43, 67, 3)), 8, 2, interlace=True)
    # Renders.
    add('render_like_320x240', render_like(320, 240, 0.0), 8, 2)
    add('render_like_320x240_b', render_like(320, 240, 0.05), 8, 2)
    add('render_like_640x360', render_like(640, 360, 0.3), 8, 2)
    return imgs


def trns_bytes(color_type, depth, extra):
    if 'trns_alpha' in extra:
        return bytes(extra['trns_alpha'])
    if 'trns_value' in extra:
        return b''.join(struct.pack('>H', v) for v in extra['trns_value'])
    return None


def hashes(path, size):
    with Image.open(path) as im:
        im.load()
        return {
            'ahash': str(imagehash_ref.average_hash(im, size)),
            'dhash': str(imagehash_ref.dhash(im, size)),
            'phash': str(imagehash_ref.phash(im, size)),
        }


def main():
    os.makedirs(OUT, exist_ok=True)
    records = []
    for name, samples, depth, color_type, extra in make_images():
        path = os.path.join(OUT, name + '.png')
        data = encode_png(samples, depth, color_type, palette=extra.get('palette'),
                          trns=trns_bytes(color_type, depth, extra), interlace=extra.get('interlace', False))
        with open(path, 'wb') as f:
            f.write(data)
        rgba = expected_rgba8(samples, depth, color_type, palette=extra.get('palette'),
                              trns_value=extra.get('trns_value'), trns_alpha=extra.get('trns_alpha'))
        with Image.open(path) as im:
            mode, size = im.mode, im.size
        assert size == (samples.shape[1], samples.shape[0])
        records.append({
            'file': name + '.png',
            'pillow_mode': mode,
            'width': int(samples.shape[1]),
            'height': int(samples.shape[0]),
            'sha256': hashlib.sha256(np.ascontiguousarray(rgba).tobytes()).hexdigest(),
            'hash8': hashes(path, 8),
            'hash16': hashes(path, 16),
        })
    meta = {
        'generator': 'tests/hash/python/make_hash_fixtures.py',
        'reference': 'imagehash %s (transcribed), Pillow %s, numpy %s, scipy %s' % (
            imagehash_ref.__version__, PIL.__version__, np.__version__, __import__('scipy').__version__),
        'images': records,
    }
    with open(os.path.join(OUT, 'expected.json'), 'w') as f:
        json.dump(meta, f, indent=1, sort_keys=True)
        f.write('\n')
    # The same values as plain columns, for the C++ tests (no JSON parser in the C++ stack).
    with open(os.path.join(OUT, 'expected.tsv'), 'w') as f:
        f.write('# file\twidth\theight\tsha256\tahash8\tdhash8\tphash8\tahash16\tdhash16\tphash16\n')
        for r in records:
            cols = [r['file'], str(r['width']), str(r['height']), r['sha256']]
            cols += [r[k][h] for k in ('hash8', 'hash16') for h in ('ahash', 'dhash', 'phash')]
            f.write('\t'.join(cols) + '\n')
    total = sum(os.path.getsize(os.path.join(OUT, r['file'])) for r in records)
    print('%d fixtures, %d bytes of PNG, in %s' % (len(records), total, OUT))


if __name__ == '__main__':
    main()
