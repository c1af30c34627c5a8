#!/usr/bin/env python3
"""Writes scenes/demo.rib: the Newell teapot (32 bicubic Bezier patches) on a floor, lit by
a key spotlight, a fill light and an ambient light. The ten unique patches below are the
classic teapot data; the rest follow by the teapot's symmetry."""
import sys

RIM = [(1.4,0,2.4),(1.4,-0.784,2.4),(0.784,-1.4,2.4),(0,-1.4,2.4),
       (1.3375,0,2.53125),(1.3375,-0.749,2.53125),(0.749,-1.3375,2.53125),(0,-1.3375,2.53125),
       (1.4375,0,2.53125),(1.4375,-0.805,2.53125),(0.805,-1.4375,2.53125),(0,-1.4375,2.53125),
       (1.5,0,2.4),(1.5,-0.84,2.4),(0.84,-1.5,2.4),(0,-1.5,2.4)]
BODY_UP = [(1.5,0,2.4),(1.5,-0.84,2.4),(0.84,-1.5,2.4),(0,-1.5,2.4),
           (1.75,0,1.875),(1.75,-0.98,1.875),(0.98,-1.75,1.875),(0,-1.75,1.875),
           (2,0,1.35),(2,-1.12,1.35),(1.12,-2,1.35),(0,-2,1.35),
           (2,0,0.9),(2,-1.12,0.9),(1.12,-2,0.9),(0,-2,0.9)]
BODY_LO = [(2,0,0.9),(2,-1.12,0.9),(1.12,-2,0.9),(0,-2,0.9),
           (2,0,0.45),(2,-1.12,0.45),(1.12,-2,0.45),(0,-2,0.45),
           (1.5,0,0.225),(1.5,-0.84,0.225),(0.84,-1.5,0.225),(0,-1.5,0.225),
           (1.5,0,0.15),(1.5,-0.84,0.15),(0.84,-1.5,0.15),(0,-1.5,0.15)]
HANDLE_UP = [(-1.6,0,2.025),(-1.6,-0.3,2.025),(-1.5,-0.3,2.25),(-1.5,0,2.25),
             (-2.3,0,2.025),(-2.3,-0.3,2.025),(-2.5,-0.3,2.25),(-2.5,0,2.25),
             (-2.7,0,2.025),(-2.7,-0.3,2.025),(-3,-0.3,2.25),(-3,0,2.25),
             (-2.7,0,1.8),(-2.7,-0.3,1.8),(-3,-0.3,1.8),(-3,0,1.8)]
HANDLE_LO = [(-2.7,0,1.8),(-2.7,-0.3,1.8),(-3,-0.3,1.8),(-3,0,1.8),
             (-2.7,0,1.575),(-2.7,-0.3,1.575),(-3,-0.3,1.35),(-3,0,1.35),
             (-2.5,0,1.125),(-2.5,-0.3,1.125),(-2.65,-0.3,0.9375),(-2.65,0,0.9375),
             (-2,0,0.9),(-2,-0.3,0.9),(-1.9,-0.3,0.6),(-1.9,0,0.6)]
SPOUT_LO = [(1.7,0,1.425),(1.7,-0.66,1.425),(1.7,-0.66,0.6),(1.7,0,0.6),
            (2.6,0,1.425),(2.6,-0.66,1.425),(3.1,-0.66,0.825),(3.1,0,0.825),
            (2.3,0,2.1),(2.3,-0.25,2.1),(2.4,-0.25,2.025),(2.4,0,2.025),
            (2.7,0,2.4),(2.7,-0.25,2.4),(3.3,-0.25,2.4),(3.3,0,2.4)]
SPOUT_UP = [(2.7,0,2.4),(2.7,-0.25,2.4),(3.3,-0.25,2.4),(3.3,0,2.4),
            (2.8,0,2.475),(2.8,-0.25,2.475),(3.525,-0.25,2.49375),(3.525,0,2.49375),
            (2.9,0,2.475),(2.9,-0.15,2.475),(3.45,-0.15,2.5125),(3.45,0,2.5125),
            (2.8,0,2.4),(2.8,-0.15,2.4),(3.2,-0.15,2.4),(3.2,0,2.4)]
LID_TOP = [(0,0,3.15)]*4 + [(0.8,0,3.15),(0.8,-0.45,3.15),(0.45,-0.8,3.15),(0,-0.8,3.15)] + \
          [(0,0,2.85)]*4 + [(0.2,0,2.7),(0.2,-0.112,2.7),(0.112,-0.2,2.7),(0,-0.2,2.7)]
LID_LO = [(0.2,0,2.7),(0.2,-0.112,2.7),(0.112,-0.2,2.7),(0,-0.2,2.7),
          (0.4,0,2.55),(0.4,-0.224,2.55),(0.224,-0.4,2.55),(0,-0.4,2.55),
          (1.3,0,2.55),(1.3,-0.728,2.55),(0.728,-1.3,2.55),(0,-1.3,2.55),
          (1.3,0,2.4),(1.3,-0.728,2.4),(0.728,-1.3,2.4),(0,-1.3,2.4)]
BOTTOM = [(0,0,0)]*4 + [(1.425,0,0),(1.425,0.798,0),(0.798,1.425,0),(0,1.425,0),
          (1.5,0,0.075),(1.5,0.84,0.075),(0.84,1.5,0.075),(0,1.5,0.075),
          (1.5,0,0.15),(1.5,0.84,0.15),(0.84,1.5,0.15),(0,1.5,0.15)]


def quarter_turns(patch, sign):
    """The patch and its three copies turned by sign*90 degrees about z each time."""
    out, p = [patch], patch
    for _ in range(3):
        p = [(y, -x, z) if sign < 0 else (-y, x, z) for (x, y, z) in p]
        out.append(p)
    return out


def mirrored(patch):
    """The mirror image in y, with each row reversed to keep the orientation."""
    rows = [patch[i * 4:(i + 1) * 4] for i in range(4)]
    return [(x, -y, z) for row in rows for (x, y, z) in reversed(row)]


def patches():
    out = []
    for p in (RIM, BODY_UP, BODY_LO):
        out += quarter_turns(p, -1)
    for p in (HANDLE_UP, HANDLE_LO, SPOUT_LO, SPOUT_UP):
        out += [p, mirrored(p)]
    for p in (LID_TOP, LID_LO):
        out += quarter_turns(p, -1)
    out += quarter_turns(BOTTOM, +1)
    return out


def main():
    w = sys.stdout.write
    w("##RenderMan RIB\n# The Newell teapot: 32 bicubic Bezier patches. Made by scenes/tools/make_demo.py.\n")
    w('version 3.04\nDisplay "demo.tif" "file" "rgba"\nFormat 640 480 1\nPixelSamples 4 4\n')
    w('PixelFilter "gaussian" 2 2\nProjection "perspective" "fov" 35\nShadingRate 1\n')
    w('Translate 0 0 11\nRotate -115 1 0 0\nRotate -30 0 0 1\nTranslate 0 0 -1.3\n')
    w('WorldBegin\n  LightSource "ambientlight" 1 "intensity" 0.08\n')
    w('  LightSource "spotlight" 2 "from" [-9 3 10] "to" [0 0 1] "intensity" 110 '
      '"coneangle" 0.5 "conedeltaangle" 0.1 "lightcolor" [1 0.95 0.85]\n')
    w('  LightSource "distantlight" 3 "from" [8 4 3] "to" [0 0 0] "intensity" 0.35 '
      '"lightcolor" [0.6 0.7 1]\n')
    w('  AttributeBegin\n    Color [0.7 0.7 0.72]\n    Surface "matte"\n')
    w('    Polygon "P" [-8 -8 0  8 -8 0  8 8 0  -8 8 0]\n  AttributeEnd\n')
    w('  AttributeBegin\n    Color [0.85 0.25 0.12]\n')
    w('    Surface "plastic" "Ks" 0.6 "Kd" 0.6 "roughness" 0.08\n')
    w('    Basis "bezier" 3 "bezier" 3\n')
    for p in patches():
        coords = " ".join(f"{x:g} {y:g} {z:g}" for (x, y, z) in p)
        w(f'    Patch "bicubic" "P" [{coords}]\n')
    w('  AttributeEnd\n')
    w('  AttributeBegin\n    Translate -2.6 -2.4 0.8\n    Color [0.2 0.45 0.85]\n')
    w('    Surface "shinymetal" "Ks" 0.9 "roughness" 0.05\n    Sphere 0.8 -0.8 0.8 360\n  AttributeEnd\n')
    w('  AttributeBegin\n    Translate 2.6 3.4 0\n    Color [0.3 0.75 0.35]\n    Surface "plastic"\n')
    w('    Cylinder 0.5 0 1.2 360\n    Translate 0 0 1.2\n    Disk 0 0.5 360\n  AttributeEnd\n')
    w('WorldEnd\n')


if __name__ == "__main__":
    main()
