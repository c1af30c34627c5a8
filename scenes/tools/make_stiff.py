#!/usr/bin/env python3
"""Writes the generated scenes of scenes/stiff/ (those too long to write by hand):
deep transparent stacks, deep nesting and a chain of archives. Run from anywhere."""
import math
import random
from pathlib import Path

STIFF = Path(__file__).resolve().parent.parent / "stiff"


def layers(name, count, opacity, expect_alpha, shuffle, note):
    lines = [f"## expect: render", f"## check: mean-alpha {expect_alpha:.6f} 0.0001",
             f"## check: mean-rgb {expect_alpha:.6f} {expect_alpha:.6f} {expect_alpha:.6f} 0.0001"]
    lines += [f"# {line}" for line in note]
    lines += ["# Written by scenes/tools/make_stiff.py.", "Format 16 16 1", "PixelSamples 2 2",
              'PixelFilter "box" 1 1', "WorldBegin", '  Surface "constant"',
              f"  Opacity [{opacity} {opacity} {opacity}]"]
    depths = [1 + 0.01 * k for k in range(count)]
    if shuffle:
        random.Random(7).shuffle(depths)
    for z in depths:
        lines.append(f'  Polygon "P" [-1 -1 {z:.2f}  1 -1 {z:.2f}  1 1 {z:.2f}  -1 1 {z:.2f}]')
    lines.append("WorldEnd")
    (STIFF / name).write_text("\n".join(lines) + "\n")


def stacked():
    a = 1 - (1 - 0.01) ** 500
    layers("stacked_layers_500.rib", 500, 0.01, a, False,
           ["500 full-screen layers of opacity 0.01 (white): alpha = 1 - 0.99^500, and the",
            "premultiplied colour the same. All 500 fragments of each sample are kept."])
    # Layers in shuffled depth order; compositing stops at the layer that reaches othreshold.
    k = math.ceil(math.log(1 - 0.996) / math.log(0.95))
    a = 1 - 0.95 ** k
    layers("stacked_layers_culled.rib", 2000, 0.05, a, True,
           ["2000 layers of opacity 0.05 in shuffled depth order: more than limit \"fragments\"",
            f"(1024), but the front {k} reach \"othreshold\" 0.996, so the ones behind are culled",
            f"and memory stays bounded: alpha = 1 - 0.95^{k}."])


def deep_nesting():
    depth = 5000
    lines = ["## expect: render", "## check: mean-alpha 0.25 0.01",
             f"# {depth} nested AttributeBegin/TransformBegin blocks, each moving a little;",
             "# the square at the bottom lands in the middle of the screen.",
             "# Written by scenes/tools/make_stiff.py.",
             "Format 64 64 1", "PixelSamples 4 4", 'PixelFilter "box" 1 1', "WorldBegin",
             '  Surface "constant"']
    for i in range(depth):
        lines.append("AttributeBegin TransformBegin Translate 0.0001 0 0")
    lines.append("Translate -0.5 0 0")
    lines.append('Polygon "P" [-0.5 -0.5 1  0.5 -0.5 1  0.5 0.5 1  -0.5 0.5 1]')
    for i in range(depth):
        lines.append("TransformEnd AttributeEnd")
    lines.append("WorldEnd")
    (STIFF / "deep_nesting.rib").write_text("\n".join(lines) + "\n")


def archive_chain():
    n = 40
    d = STIFF / "archives"
    d.mkdir(exist_ok=True)
    for i in range(1, n + 1):
        body = [f"# Link {i} of {n} (scenes/stiff/deep_archives.rib). Written by make_stiff.py.",
                "AttributeBegin", "Translate 0.0125 0 0"]
        if i < n:
            body.append(f'ReadArchive "chain_{i + 1:02d}.rib"')
        else:
            body.append('Polygon "P" [-1 -0.5 1  0 -0.5 1  0 0.5 1  -1 0.5 1]')
        body.append("AttributeEnd")
        (d / f"chain_{i:02d}.rib").write_text("\n".join(body) + "\n")
    lines = ["## expect: render", "## check: mean-alpha 0.25 0.01",
             f"# A chain of {n} archives, each reading the next by a name relative to itself (under",
             "# limit \"archivedepth\"); each moves by 0.0125, so the square from the last",
             "# lands at x in [-0.5, 0.5].",
             "# Written by scenes/tools/make_stiff.py.",
             "Format 64 64 1", "PixelSamples 4 4", 'PixelFilter "box" 1 1', "WorldBegin",
             '  Surface "constant"', '  ReadArchive "archives/chain_01.rib"', "WorldEnd"]
    (STIFF / "deep_archives.rib").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    stacked()
    deep_nesting()
    archive_chain()
