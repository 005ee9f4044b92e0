#!/usr/bin/python3
"""How far the phash moves for small changes of a rendered frame (a table for issue 6).

  /usr/bin/python3 tests/hash/python/phash_distance_table.py build/cardan [scenes/double.toml] [--work DIR]

Renders the scene's first animation output for 3 s (30 fps) three times: as is, again with
another --threads (a re-render), and with every link's stiffness raised by 1. Then it compares
frame 0 with: the re-render, +-1 level noise, 1-pixel shifts, later frames; and the two
stiffnesses at equal times. Distances are Hamming distances of the 256-bit (hash_size 16, as in
the hash libraries) and the 64-bit phash, all from `cardan hash`. Prints a Markdown table.
"""

import argparse
import json
import os
import subprocess
import tempfile
import tomllib

import numpy as np
from PIL import Image


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('cardan')
    ap.add_argument('scene', nargs='?', default='scenes/double.toml')
    ap.add_argument('--work', default=None, help='folder for the renders (default: a temp folder)')
    ap.add_argument('--stiffness', type=float, default=None,
                    help='stiffness of the changed run (default: the first link\'s + 1)')
    args = ap.parse_args()
    work = args.work or tempfile.mkdtemp(prefix='cardan_phash_table_')
    cardan = args.cardan

    def render(folder, *sets, threads='2'):
        cmd = [cardan, 'render', args.scene, '--out', folder, '--threads', threads, '-q',
               '--set', 'output[0].t_end=3.0', '--set', 'output[0].fps=30']
        for s in sets:
            cmd += ['--set', s]
        subprocess.run(cmd, check=True)
        sub = os.path.join(folder, os.listdir(folder)[0])
        return os.path.join(sub, sorted(os.listdir(sub))[0])

    k = args.stiffness
    if k is None:
        with open(args.scene, 'rb') as f:
            k = float(tomllib.load(f)['model']['link'][0]['stiffness']) + 1.0
    a = render(os.path.join(work, 'a'))
    b = render(os.path.join(work, 'b'), threads='1')
    c = render(os.path.join(work, 'k'), 'model.link[*].stiffness=%r' % k)
    frame = lambda folder, i: os.path.join(folder, 'frame_%06d.png' % i)  # noqa: E731

    f0 = frame(a, 0)
    im = np.asarray(Image.open(f0).convert('RGB')).astype(np.int16)
    rng = np.random.default_rng(3)
    noisy = os.path.join(work, 'noise1.png')
    Image.fromarray(np.clip(im + rng.integers(-1, 2, im.shape), 0, 255).astype(np.uint8)).save(noisy)
    right = os.path.join(work, 'shift_right1.png')
    sh = np.roll(im, 1, axis=1)
    sh[:, 0] = im[:, 0]
    Image.fromarray(sh.astype(np.uint8)).save(right)
    down = os.path.join(work, 'shift_down1.png')
    sh = np.roll(im, 1, axis=0)
    sh[0] = im[0]
    Image.fromarray(sh.astype(np.uint8)).save(down)

    rows = [
        ('re-rendered (--threads 1 vs 2)', f0, frame(b, 0)),
        ('+-1 level noise on every channel', f0, noisy),
        ('shifted 1 px right', f0, right),
        ('shifted 1 px down', f0, down),
        ('next frame (t + 1/30 s)', f0, frame(a, 1)),
        ('t + 5/30 s', f0, frame(a, 5)),
        ('t + 1 s', f0, frame(a, 30)),
        ('t + 3 s', f0, frame(a, 90)),
        ('stiffness +1, t = 0 (same state; "run" framing refits the camera)', f0, frame(c, 0)),
        ('stiffness +1, both at t = 1 s', frame(a, 30), frame(c, 30)),
        ('stiffness +1, both at t = 2 s', frame(a, 60), frame(c, 60)),
        ('stiffness +1, both at t = 3 s', frame(a, 90), frame(c, 90)),
    ]
    files = sorted({f for _, x, y in rows for f in (x, y)})

    def hashes(bits):
        out = subprocess.run([cardan, 'hash', '--json', '--bits', str(bits)] + files,
                             capture_output=True, text=True, check=True).stdout
        return {r['file']: r for r in json.loads(out)}

    h256, h64 = hashes(256), hashes(64)
    dist = lambda p, q: bin(int(p, 16) ^ int(q, 16)).count('1')  # noqa: E731
    w, h = im.shape[1], im.shape[0]
    print('| change (%s, first output, %dx%d) | same pixels (SHA-256) | phash-256 distance | phash-64 distance |'
          % (os.path.basename(args.scene), w, h))
    print('|---|---|---|---|')
    for name, x, y in rows:
        print('| %s | %s | %d | %d |' % (name, 'yes' if h256[x]['sha256'] == h256[y]['sha256'] else 'no',
                                         dist(h256[x]['phash'], h256[y]['phash']),
                                         dist(h64[x]['phash'], h64[y]['phash'])))
    print('\n(renders in %s; stiffness %g for the changed run)' % (work, k))


if __name__ == '__main__':
    main()
