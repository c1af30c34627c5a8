#!/usr/bin/env python3
"""Writes scenes/accuracy/fine_detail.rib: concentric white rings (flat annuli, made as
hyperboloids between two radii) on black, whose width shrinks outwards from 5 pixels to a
quarter of a pixel, so the outer part is detail finer than a pixel, as a fine texture is."""
from pathlib import Path

OUT = Path(__file__).resolve().parent.parent / "accuracy" / "fine_detail.rib"


def main():
    lines = ["# Accuracy study: fine, texture-like detail from geometry. Concentric rings that get",
             "# thinner outwards, down to a quarter of a pixel: aliasing shows as moire at low",
             "# sample counts. Written by scenes/tools/make_accuracy.py.",
             "Format 192 192 1", 'PixelFilter "gaussian" 2 2',
             'Display "fine_detail.exr" "file" "rgba"', "WorldBegin", '  Surface "constant"']
    r, k = 0.98, 0
    lines.append("  Translate 0 0 1")
    while r > 0.01:
        w = 0.0025 + 0.06 * (1 - r) ** 1.5  # ring width in screen units (96 pixels per unit)
        inner = max(r - w, 0.0)
        if k % 2 == 0:
            lines.append(f"  Hyperboloid {inner:.5f} 0 0  {r:.5f} 0 0  360")
        r = inner
        k += 1
    lines.append("WorldEnd")
    OUT.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
