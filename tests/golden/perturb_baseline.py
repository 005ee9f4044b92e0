"""Makes the baseline of "another machine" for the pixel check test (check_pixels_test.sh): copies
a baseline folder with every PNG perturbed, and a hash library whose sha256 and phash are those of
the perturbed images, as `cardan render --write-hashes --baseline-dir` would have written there.

  perturb_baseline.py CARDAN LIB_IN BASE_IN LIB_OUT BASE_OUT noise FRACTION LEVELS SEED
      FRACTION of the pixels (rounded) get one of R, G, B moved by +-LEVELS (away from the clip)
  perturb_baseline.py CARDAN LIB_IN BASE_IN LIB_OUT BASE_OUT shift DX
      every image shifted DX pixels to the right, its first column repeated

Prints one line per file: `FILE CHANGED TOTAL MAXDIFF`, the pixels that differ from the input
image, the pixel count and the largest channel difference, counted here from the decoded images.
The sha256 is hashlib's of Pillow's RGBA bytes (top row first); the phash comes from `cardan hash`.
"""
import hashlib
import os
import random
import re
import shutil
import subprocess
import sys

from PIL import Image


def perturb_noise(img, fraction, levels, rng):
    px = img.load()
    w, h = img.size
    n = round(fraction * w * h)
    for p in rng.sample(range(w * h), n):
        x, y = p % w, p // w
        v = list(px[x, y])
        c = rng.randrange(3)
        d = levels if rng.random() < 0.5 else -levels
        if not 0 <= v[c] + d <= 255:
            d = -d
        v[c] += d
        px[x, y] = tuple(v)


def perturb_shift(img, dx):
    w, h = img.size
    out = img.copy()
    out.paste(img.crop((0, 0, w - dx, h)), (dx, 0))
    for x in range(dx):
        out.paste(img.crop((0, 0, 1, h)), (x, 0))
    return out


def main():
    cardan, lib_in, base_in, lib_out, base_out, mode = sys.argv[1:7]
    args = sys.argv[7:]
    rng = random.Random(int(args[2]) if mode == 'noise' else 0)
    if os.path.exists(base_out):
        shutil.rmtree(base_out)
    text = open(lib_in).read()
    files = re.findall(r'^file = "([^"]+)"$', text, re.M)
    for f in files:
        src, dst = os.path.join(base_in, f), os.path.join(base_out, f)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        img = Image.open(src).convert('RGBA')
        if mode == 'noise':
            new = img.copy()
            perturb_noise(new, float(args[0]), int(args[1]), rng)
        elif mode == 'shift':
            new = perturb_shift(img, int(args[0]))
        else:
            sys.exit('perturb_baseline.py: mode must be noise or shift')
        new.save(dst)
        a, b = img.tobytes(), new.tobytes()
        changed = sum(1 for i in range(0, len(a), 4) if a[i:i + 4] != b[i:i + 4])
        maxdiff = max(abs(x - y) for x, y in zip(a, b))
        print(f, changed, img.size[0] * img.size[1], maxdiff)
        sha = hashlib.sha256(b).hexdigest()
        words = subprocess.run([cardan, 'hash', '--bits', '256', dst], check=True, capture_output=True,
                               text=True).stdout.split()
        phash = words[words.index('phash') + 1]
        # The entry of f: one accepted baseline, the perturbed image's.
        entry = re.compile(r'(^file = "' + re.escape(f) + r'"\naccepted = \[\n).*?(^\]$)', re.M | re.S)
        text, n = entry.subn(lambda m: m.group(1) + '  { sha256 = "%s", phash = "%s", stack = "another machine" },\n'
                             % (sha, phash) + m.group(2), text)
        assert n == 1, f
    with open(lib_out, 'w') as out:
        out.write(text)


main()
