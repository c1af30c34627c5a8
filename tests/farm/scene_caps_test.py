#!/usr/bin/env python3
"""Issue 14 item 4: one scene must not take the farm down. Scenes that raise their own limits
(an archive chain that reads each level twice, a gzip bomb behind a raised "ribbytes", a
frame of 268 M buckets) are analysed in a capped child process: the job fails with a message
naming the coordinator's cap, the coordinator's own memory stays small, and a restart does
not analyse them again. Real processes on loopback; every wait is bounded.

usage: scene_caps_test.py BIN_DIR SCENES_DIR"""
import gzip
import json
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from farm_util import Farm, end_run, proc_memory_cpu  # noqa: E402

BIN = sys.argv[1]
CAPS = ["--analysis-memory-mb", "256", "--analysis-seconds", "3", "--lease-timeout", "2"]


def write(path, text, mode="w"):
    with open(path, mode) as f:
        f.write(text)


def archive_chain(folder, levels=40):
    """Level k reads level k-1 twice: 2^40 reads, each tiny."""
    write(os.path.join(folder, "level0.rib"), "Sphere 1 -1 1 360\n")
    for k in range(1, levels + 1):
        write(os.path.join(folder, f"level{k}.rib"),
              f'ReadArchive "level{k - 1}.rib"\nReadArchive "level{k - 1}.rib"\n')
    scene = os.path.join(folder, "chain.rib")
    write(scene, f'Option "limits" "archivedepth" [1000]\nFormat 32 32 1\nWorldBegin\n'
                 f'ReadArchive "level{levels}.rib"\nWorldEnd\n')
    return scene


def gzip_bomb(folder, inflated_mib=600):
    """A few hundred kB of gzip that inflates to `inflated_mib` MiB of comment text."""
    chunk = ("#" + "x" * 1022 + "\n").encode()
    with gzip.open(os.path.join(folder, "bomb.rib.gz"), "wb", compresslevel=9) as f:
        for _ in range(inflated_mib * 1024):
            f.write(chunk)
    scene = os.path.join(folder, "bomb.rib")
    write(scene, 'Option "limits" "ribbytes" [1e12]\nFormat 32 32 1\nWorldBegin\n'
                 'ReadArchive "bomb.rib.gz"\nWorldEnd\n')
    return scene


def huge_frame(folder):
    scene = os.path.join(folder, "huge.rib")
    write(scene, 'Option "limits" "imagepixels" [1e12]\nFormat 16384 16384 1\nWorldBegin\n'
                 'Sphere 1 -1 1 360\nWorldEnd\n')
    return scene


def wait_state(farm, job, timeout=60):
    deadline = time.time() + timeout
    while time.time() < deadline:
        st = farm.reyes("status", job, "--json", timeout=10)
        view = json.loads(st.stdout)
        if view["state"] in ("done", "failed", "cancelled"):
            return view
        time.sleep(0.2)
    raise AssertionError(f"job {job} did not finish")


def submit(farm, scene, extra=()):
    r = farm.reyes("submit", scene, *extra, timeout=120)
    return r.stdout.strip()


def main():
    root = tempfile.mkdtemp(prefix="reyes-scene-caps-")
    farm = Farm(BIN, root, coord_args=CAPS)
    failures = 0
    passed = False
    try:
        scenes = os.path.join(root, "scenes")
        os.makedirs(scenes)
        farm.start_coordinator()
        cases = [
            ("archive chain", archive_chain(scenes), (), "the coordinator allows"),
            ("gzip bomb", gzip_bomb(scenes), (), "memory the coordinator allows"),
            ("268 M buckets", huge_frame(scenes), ("--bucket-size", "1"), "--max-buckets-per-frame"),
        ]
        jobs = []
        for name, scene, extra, expect in cases:
            t0 = time.time()
            job = submit(farm, scene, extra)
            view = wait_state(farm, job)
            ok = view["state"] == "failed" and expect in view["error"]
            print(f"{'ok' if ok else 'FAIL'}: {name}: {view['state']} in {time.time() - t0:.1f}s: "
                  f"{view['error'][:160]}", flush=True)
            failures += not ok
            jobs.append(job)
        hwm_kb, _ = proc_memory_cpu(farm.coord.pid)
        ok = hwm_kb < 200 * 1024
        print(f"{'ok' if ok else 'FAIL'}: coordinator peak RSS {hwm_kb / 1024:.0f} MiB (< 200)", flush=True)
        failures += not ok
        # A restart must not analyse these scenes again: it is up at once and small.
        farm.coord.kill()
        farm.coord.wait(timeout=10)
        farm.addr = None  # it picks a new port
        os.remove(os.path.join(root, "coordinator.port"))
        t0 = time.time()
        farm.start_coordinator()
        up = time.time() - t0
        hwm_kb, _ = proc_memory_cpu(farm.coord.pid)
        states = [farm.reyes("status", j, "--json", timeout=10).stdout for j in jobs]
        ok = up < 15 and hwm_kb < 200 * 1024 and all('"failed"' in s for s in states)
        print(f"{'ok' if ok else 'FAIL'}: restart in {up:.1f}s, peak RSS {hwm_kb / 1024:.0f} MiB, "
              f"jobs still failed", flush=True)
        failures += not ok
        died = farm.coordinator_died()
        if died:
            print(f"FAIL: coordinator {died}")
            failures += 1
        passed = failures == 0
    finally:
        status = end_run(farm, root, passed, failures)
    return status


if __name__ == "__main__":
    sys.exit(main())
