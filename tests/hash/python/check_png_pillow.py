"""Decodes every NAME.png in a folder with Pillow and compares it with NAME.rgba (the expected
RGBA8 pixels, top row first) and NAME.json ({"width", "height", "mode", "text": [[key, value]]}),
as written by the cardan_tests_hash case "encode_png files decode with Pillow".
Exit status 0 when all match, 1 otherwise (each mismatch printed).
    /usr/bin/python3 check_png_pillow.py DIR"""
import json
import sys
from pathlib import Path

from PIL import Image


def check(png):
    expected = json.loads(png.with_suffix(".json").read_text(encoding="utf-8"))
    want = png.with_suffix(".rgba").read_bytes()
    with Image.open(png) as im:
        im.verify()  # chunk CRCs and structure
    with Image.open(png) as im:
        im.load()
        problems = []
        if im.size != (expected["width"], expected["height"]):
            problems.append(f"size {im.size}")
        if im.mode != expected["mode"]:
            problems.append(f"mode {im.mode}, expected {expected['mode']}")
        got = im.convert("RGBA").tobytes()
        if got != want:
            first = next((i for i in range(min(len(got), len(want))) if got[i] != want[i]), None)
            problems.append(f"pixels differ (first at byte {first}, sizes {len(got)} / {len(want)})")
        text = [[k, v] for k, v in im.text.items()]
        if text != expected["text"]:
            problems.append(f"text {text!r}, expected {expected['text']!r}")
    return problems


def main():
    folder = Path(sys.argv[1])
    files = sorted(folder.glob("*.png"))
    if not files:
        print(f"no PNG files in {folder}")
        return 1
    bad = 0
    for png in files:
        problems = check(png)
        if problems:
            bad += 1
            print(f"{png.name}: " + "; ".join(problems))
    print(f"pillow: {len(files) - bad} of {len(files)} files decode as expected")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
