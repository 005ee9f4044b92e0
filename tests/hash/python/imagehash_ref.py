"""Independent reference for `cardan hash`: reproduces imagehash 4.3.2's ahash/dhash/phash.

Written for this project from imagehash's documented behaviour (imagehash is not installable
here); it calls Pillow, numpy and scipy directly. Runs with Debian's /usr/bin/python3.
"""

import numpy as np
import scipy.fftpack
from PIL import Image

# The imagehash release whose output these functions reproduce (recorded in the fixtures).
__version__ = '4.3.2'


def _gray_resized(image, width, height):
    """Pillow's 8-bit luma of `image`, resampled with LANCZOS to width x height, as a uint8 array."""
    return np.asarray(image.convert('L').resize((width, height), Image.LANCZOS))


def _check_size(hash_size):
    if hash_size < 2:
        raise ValueError('hash_size must be at least 2, got %r' % (hash_size,))


class BitHash:
    """A boolean matrix printed as imagehash prints hashes: row-major bits, first bit most
    significant, as lower-case hex zero-padded to ceil(bits / 4) digits."""

    def __init__(self, bits):
        self.bits = np.asarray(bits, dtype=bool)

    def __str__(self):
        flat = self.bits.reshape(-1)
        value = 0
        for b in flat:
            value = (value << 1) | int(b)
        digits = (flat.size + 3) // 4
        return format(value, 'x').rjust(digits, '0')

    def __sub__(self, other):
        """Hamming distance between two hashes of the same size."""
        if self.bits.size != other.bits.size:
            raise TypeError('hashes differ in size: %d and %d bits' % (self.bits.size, other.bits.size))
        return int(np.count_nonzero(self.bits.reshape(-1) != other.bits.reshape(-1)))


def average_hash(image, hash_size=8):
    """Bit set where the hash_size x hash_size luma thumbnail is brighter than its mean."""
    _check_size(hash_size)
    thumb = _gray_resized(image, hash_size, hash_size)
    return BitHash(thumb > np.mean(thumb))


def dhash(image, hash_size=8):
    """Bit set where a pixel of the (hash_size + 1) x hash_size thumbnail is brighter than its
    left neighbour."""
    _check_size(hash_size)
    thumb = _gray_resized(image, hash_size + 1, hash_size)
    return BitHash(thumb[:, 1:] > thumb[:, :-1])


def phash(image, hash_size=8, highfreq_factor=4):
    """Bit set where a low-frequency coefficient of the unnormalised 2-D DCT-II (columns first,
    then rows) of the (4 hash_size)^2 thumbnail exceeds the median of the hash_size^2 block."""
    _check_size(hash_size)
    side = hash_size * highfreq_factor
    thumb = _gray_resized(image, side, side)
    coeffs = scipy.fftpack.dct(scipy.fftpack.dct(thumb, axis=0), axis=1)
    low = coeffs[:hash_size, :hash_size]
    return BitHash(low > np.median(low))
