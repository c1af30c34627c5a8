#!/usr/bin/env python3
"""Farm benchmarks, measured in one run as ratios (the machine is shared and noisy):
  - speed-up of 2 workers over 1 (one render thread each) on a scene of 30 s or more;
  - the embedded farm's overhead over a direct render (`reyes render` vs `--local`).
usage: farm_scaling.py BUILD_BIN_DIR SCENES_DIR [scale]"""
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time

BIN, SCENES = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SCALE = float(sys.argv[3]) if len(sys.argv) > 3 else 2.5


def heavy_scene(folder):
    """frames.rib with a larger image and more samples, so one worker needs 30 s or more."""
    shutil.copy(os.path.join(SCENES, "farm", "world.rib"), folder)
    text = open(os.path.join(SCENES, "farm", "frames.rib")).read()
    w, h = int(640 * SCALE), int(480 * SCALE)
    text = re.sub(r"Format \d+ \d+ 1", f"Format {w} {h} 1", text)
    text = text.replace("PixelSamples 4 4", "PixelSamples 5 5")
    path = os.path.join(folder, "heavy.rib")
    open(path, "w").write(text)
    return path


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


def run(args, cwd):
    t0 = time.time()
    subprocess.run(args, cwd=cwd, check=True, capture_output=True, timeout=3600)
    return time.time() - t0


def farm_time(scene, workers, threads, cwd):
    port = free_port()
    addr = f"127.0.0.1:{port}"
    procs = [subprocess.Popen([os.path.join(BIN, "reyes-coordinator"), "--listen", addr, "--data-dir",
                               os.path.join(cwd, f"coord{workers}")], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)]
    try:
        for i in range(workers):
            procs.append(subprocess.Popen([os.path.join(BIN, "reyes-worker"), "--coordinator", addr, "--threads",
                                           str(threads), "--cache-dir", os.path.join(cwd, f"cache{workers}-{i}")],
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        time.sleep(1.0)
        return run([os.path.join(BIN, "reyes"), "submit", scene, "--coordinator", addr, "--wait", "-q",
                    "-o", "out.tif"], cwd)
    finally:
        for p in procs:
            p.kill()
            p.wait()


def main():
    tmp = tempfile.mkdtemp(prefix="reyes-farm-bench-")
    try:
        scene = heavy_scene(tmp)
        one = farm_time(scene, 1, 1, tmp)
        two = farm_time(scene, 2, 1, tmp)
        local = run([os.path.join(BIN, "reyes"), "render", scene, "--local", "-q", "-o", "out.tif"], tmp)
        embedded = run([os.path.join(BIN, "reyes"), "render", scene, "-q", "-o", "out.tif"], tmp)
        print(f"scene: {scene} (3 frames, scale {SCALE})")
        print(f"farm, 1 worker x 1 thread:  {one:7.2f} s")
        print(f"farm, 2 workers x 1 thread: {two:7.2f} s   speed-up {one / two:.2f}x")
        print(f"direct render, 2 threads:   {local:7.2f} s")
        print(f"embedded farm, 2 threads:   {embedded:7.2f} s   overhead {100 * (embedded / local - 1):.1f}%")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
