"""Writes tests/hash/fixtures/text_chunks_rgb_16x8.png with Pillow: one chunk of each text kind
(tEXt, zTXt, iTXt plain and compressed, a Latin-1 keyword), for the read_png_text tests and as a
fuzzing seed. Run with /usr/bin/python3 (Debian's python3-pil)."""
from pathlib import Path

from PIL import Image, PngImagePlugin

TEXT = [
    ("Title", "plain tEXt"),
    ("Comment", "zTXt " * 40 + "end"),
    ("Author", "J\u00fcrgen \u2211 plain iTXt"),
    ("Description", "compressed iTXt \u00fcn\u00efc\u00f6d\u00e9 " * 10),
    ("Gr\u00f6\u00dfe", "Latin-1 tEXt: gro\u00df"),
]


def main():
    info = PngImagePlugin.PngInfo()
    info.add_text(TEXT[0][0], TEXT[0][1])
    info.add_text(TEXT[1][0], TEXT[1][1], zip=True)
    info.add_itxt(TEXT[2][0], TEXT[2][1], lang="de", tkey="Autor", zip=False)
    info.add_itxt(TEXT[3][0], TEXT[3][1], zip=True)
    info.add_text(TEXT[4][0], TEXT[4][1])
    im = Image.new("RGB", (16, 8))
    im.putdata([(x * 16, y * 32, 128) for y in range(8) for x in range(16)])
    out = Path(__file__).resolve().parents[1] / "fixtures" / "text_chunks_rgb_16x8.png"
    im.save(out, pnginfo=info)
    print(out)


if __name__ == "__main__":
    main()
