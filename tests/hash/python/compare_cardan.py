#!/usr/bin/python3
"""Compares `cardan hash` with the Python reference (imagehash 4.3.2 on Pillow 9.4) file by file.

  /usr/bin/python3 tests/hash/python/compare_cardan.py build/cardan FILE.png...
  /usr/bin/python3 tests/hash/python/compare_cardan.py build/cardan --random 300 [--seed 1] [--keep DIR]

Prints, for every file and hash size (8 and 16), the hashes from both, marks differences, and
exits 1 if any differ. --random N writes N images of random size, content and PNG format
(through Pillow and through the hand encoder of make_hash_fixtures.py) and compares those.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import imagehash_ref  # noqa: E402
import make_hash_fixtures as fx  # noqa: E402


def python_hashes(path, size):
    with Image.open(path) as im:
        im.load()
        return {'ahash': str(imagehash_ref.average_hash(im, size)),
                'dhash': str(imagehash_ref.dhash(im, size)),
                'phash': str(imagehash_ref.phash(im, size))}


def cardan_hashes(cardan, files, bits):
    out = {}
    for start in range(0, len(files), 200):
        chunk = files[start:start + 200]
        run = subprocess.run([cardan, 'hash', '--json', '--bits', str(bits)] + chunk,
                             capture_output=True, text=True)
        if run.returncode != 0:
            sys.stderr.write(run.stderr)
        for rec in json.loads(run.stdout):
            out[rec['file']] = rec
    return out


def content(rng, h, w):
    kind = rng.integers(0, 7)
    if kind == 0:
        return rng.integers(0, 256, (h, w)), 'noise'
    if kind == 1:
        y, x = np.mgrid[0:h, 0:w]
        a, b = rng.uniform(-3, 3, 2)
        return np.clip(128 + a * x + b * y + rng.normal(0, 2, (h, w)), 0, 255), 'gradient'
    if kind == 2:
        return np.full((h, w), rng.integers(0, 256)), 'constant'
    if kind == 3:
        half = rng.integers(0, 256, (h, (w + 1) // 2))
        return np.hstack([half, half[:, ::-1]])[:, :w], 'mirror'
    if kind == 4:
        levels = rng.integers(0, 256, rng.integers(2, 4))
        return levels[rng.integers(0, len(levels), (h, w))], 'levels'
    if kind == 5:
        v = rng.integers(0, 255)
        return v + (rng.random((h, w)) < 0.5), 'near_tie'
    bs = int(rng.integers(1, 9))
    blocks = rng.integers(0, 256, (h // bs + 1, w // bs + 1))
    return np.kron(blocks, np.ones((bs, bs)))[:h, :w], 'blocks'


def random_images(n, seed, folder):
    rng = np.random.default_rng(seed)
    files = []
    for i in range(n):
        w = int(rng.choice([1, 2, 3, 5, 8, 9, 16, 17, 31, 32, 33, 64, 65])) if rng.random() < 0.3 \
            else int(rng.integers(1, 400))
        h = int(rng.integers(1, 300))
        chans = [content(rng, h, w)[0] for _ in range(4)]
        kind = content(rng, 1, 1)[1]
        fmt = rng.integers(0, 9)
        path = os.path.join(folder, 'r%04d.png' % i)
        c8 = [np.asarray(c, dtype=np.uint8) for c in chans]
        if fmt == 0:
            Image.fromarray(c8[0], 'L').save(path)
        elif fmt == 1:
            Image.fromarray(np.dstack(c8[:3]), 'RGB').save(path)
        elif fmt == 2:
            Image.fromarray(np.dstack(c8), 'RGBA').save(path)
        elif fmt == 3:
            Image.fromarray(np.dstack(c8[:3]), 'RGB').quantize(int(rng.integers(2, 256))).save(path)
        elif fmt == 4:
            Image.fromarray(np.dstack(c8[:2]), 'LA').save(path)
        elif fmt == 5:
            s = (np.asarray(chans[0], dtype=np.int64) * int(rng.choice([1, 3, 257]))) % 65536
            open(path, 'wb').write(fx.encode_png(s[:, :, None], 16, 0, interlace=bool(rng.random() < 0.5)))
        elif fmt == 6:
            s = np.dstack([np.asarray(c, dtype=np.int64) * 257 for c in chans[:3]])
            open(path, 'wb').write(fx.encode_png(s, 16, 2, interlace=bool(rng.random() < 0.5)))
        elif fmt == 7:
            s = np.asarray(chans[0], dtype=np.int64) % 16
            open(path, 'wb').write(fx.encode_png(s[:, :, None], 4, 0))
        else:
            open(path, 'wb').write(fx.encode_png(np.dstack(c8[:3]).astype(np.int64), 8, 2, interlace=True))
        files.append(path)
    return files


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('cardan')
    ap.add_argument('files', nargs='*')
    ap.add_argument('--random', type=int, default=0)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--keep', default=None)
    ap.add_argument('--quiet', action='store_true', help='print only differences and the summary')
    args = ap.parse_args()
    files = list(args.files)
    tmp = None
    if args.random:
        folder = args.keep or tempfile.mkdtemp(prefix='cardan_hash_cmp_')
        os.makedirs(folder, exist_ok=True)
        files += random_images(args.random, args.seed, folder)
    compared = differ = 0
    for bits, size in ((64, 8), (256, 16)):
        ours = cardan_hashes(args.cardan, files, bits)
        for f in files:
            ref = python_hashes(f, size)
            mine = ours.get(f)
            for k in ('ahash', 'dhash', 'phash'):
                compared += 1
                got = mine[k] if mine else '(cardan failed)'
                same = got == ref[k]
                differ += not same
                if not same or not args.quiet:
                    print('%s %-5s %2d  cardan %s  python %s  %s' % ('  ' if same else '!!', k, size,
                                                                   got, ref[k], f))
    print('%d hashes compared, %d differ' % (compared, differ))
    return 1 if differ else 0


if __name__ == '__main__':
    sys.exit(main())
