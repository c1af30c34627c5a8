#!/usr/bin/env python3
"""The farm under a full disk and big or lying uploads (issue 14, items 3, 5 and 6), with
real processes on loopback:

- the coordinator's data dir on a small tmpfs that is filled: new work is refused with
  RESOURCE_EXHAUSTED "data dir full" (before and while writing), status, fetch and the coordinator
  stay up, a job in flight keeps its buckets, and once space returns everything completes with
  the same bytes as `reyes render --local` (no tmpfs: said so, and the reserve flag is tested);
- the reserve flag (--min-free-mb) refuses work the same way on any disk;
- three concurrent 200 MiB uploads keep the coordinator's peak memory (VmHWM) far below 600 MiB;
- declared sizes are held to the bytes received.
Every wait is bounded; every process started here is ended here, and what is mounted here is
unmounted here, even on failure.

usage: disk_full_test.py BIN_DIR SCENES_DIR UPLOAD_TOOL"""
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import farm_test  # noqa: E402  (its Farm, spawn and stop_all; it reads BIN and SCENES from argv)
from farm_test import Farm, stop_all  # noqa: E402

BIN = os.path.abspath(sys.argv[1])
UPLOAD_TOOL = os.path.abspath(sys.argv[3])
RESOURCE_EXHAUSTED, INVALID_ARGUMENT = 8, 3
SCENE_TEXT = """Format 96 72 1
PixelSamples 2 2
Projection "perspective" "fov" 40
FrameBegin 1
  Display "small.tif" "file" "rgba"
  Translate 0 0 5
  WorldBegin
    LightSource "distantlight" 1 "from" [-1 2 -3] "to" [0 0 0]
    Color [0.9 0.3 0.2]
    Surface "plastic"
    Sphere 1 -1 1 360
  WorldEnd
FrameEnd
"""


def write_scene(root):
    folder = os.path.join(root, "scene")
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "small.rib")
    with open(path, "w") as f:
        f.write(SCENE_TEXT)
    return path


def local_render(root, scene):
    ref = os.path.join(root, "ref")
    os.makedirs(ref, exist_ok=True)
    r = subprocess.run([os.path.join(BIN, "reyes"), "render", scene, "--local", "-q"], cwd=ref,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return farm_test.read(os.path.join(ref, "small.tif"))


def upload(farm, *args, timeout=120):
    """Runs upload_tool; (exit code, stdout, stderr)."""
    r = subprocess.run([UPLOAD_TOOL, farm.addr, *map(str, args)], capture_output=True, text=True,
                       timeout=timeout)
    return r.returncode, r.stdout.strip(), r.stderr.strip()


def assert_refused_full(farm, scene, what):
    """submit and a raw upload are refused with RESOURCE_EXHAUSTED "data dir full"."""
    r = farm.reyes("submit", scene, "-q", check=False, timeout=60)
    assert r.returncode != 0 and "data dir full" in r.stderr, f"{what}: submit: {r.stderr}"
    rc, _, err = upload(farm, "put", 1, 99)
    assert rc == 1 and err.startswith(f"{RESOURCE_EXHAUSTED} ") and "data dir full" in err, \
        f"{what}: upload: {err}"


def assert_serving(farm, what):
    assert farm.coord.poll() is None, f"{what}: the coordinator exited ({farm.coord.returncode})"
    farm.reyes("status", "--json", timeout=20)


def fill(path, leave_bytes=0):
    """Fills the file system of `path` with a file (bounded: at most 4096 MiB written), then
    gives back leave_bytes. Returns the file's path."""
    filler = os.path.join(path, "filler")
    block = b"\0" * (1 << 20)
    with open(filler, "wb", buffering=0) as f:
        for _ in range(4096):
            try:
                f.write(block)
            except OSError:
                break
        for _ in range(1 << 12):  # the last bytes, in 4 KiB pieces
            try:
                f.write(block[:4096])
            except OSError:
                break
    if leave_bytes:
        os.truncate(filler, max(0, os.path.getsize(filler) - leave_bytes))
    return filler


def mount_tmpfs(path, mib):
    """Mounts a tmpfs of `mib` MiB at path; "" on success, else why not."""
    os.makedirs(path, exist_ok=True)
    try:
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={mib}m", "tmpfs", path],
                           capture_output=True, text=True, timeout=20)
    except (OSError, subprocess.TimeoutExpired) as e:
        return str(e)
    return "" if r.returncode == 0 else (r.stderr.strip() or f"mount exited {r.returncode}")


def unmount(path):
    if subprocess.run(["umount", path], capture_output=True, timeout=30).returncode != 0:
        subprocess.run(["umount", "-l", path], capture_output=True, timeout=30)  # still busy


def wait_state(farm, job, states, timeout=60):
    deadline = time.time() + timeout
    while time.time() < deadline:
        st = farm.status(job)
        if st["state"] in states:
            return st
        time.sleep(0.1)
    raise AssertionError(f"job {job} did not reach {states}: {farm.status(job)}")


def full_tmpfs_scenario(root, scene, ref, mnt):
    farm = Farm(root, lease_timeout=2.0, coord_args=["--min-free-mb", "0", "--max-attempts", "50"])
    farm.data = os.path.join(mnt, "coord")
    farm.start_coordinator()
    first = farm.start_worker("first")
    finished = farm.reyes("submit", scene, "-q", timeout=60).stdout.strip()
    wait_state(farm, finished, ("done",), timeout=60)
    first.kill()  # started here, ended here
    first.wait(timeout=10)
    queued = farm.reyes("submit", scene, "-q", timeout=60).stdout.strip()  # no worker now
    filler = fill(mnt)
    assert_refused_full(farm, scene, "tmpfs full")
    assert_serving(farm, "tmpfs full")
    fetched = os.path.join(root, "fetched-while-full")
    os.makedirs(fetched)
    farm.reyes("fetch", finished, cwd=fetched, timeout=60)  # fetch goes on
    assert farm_test.read(os.path.join(fetched, "small.tif")) == ref, "fetched while full"
    # Room by statvfs, but not for the blob: ENOSPC while streaming, caught and cleaned up.
    os.truncate(filler, max(0, os.path.getsize(filler) - (256 << 10)))
    rc, _, err = upload(farm, "put", 2, 98)
    assert rc == 1 and err.startswith(f"{RESOURCE_EXHAUSTED} ") and "data dir full" in err, err
    assert os.listdir(os.path.join(farm.data, "blobs", ".incoming")) == [], "temp blob left"
    filler = fill(mnt)  # full again
    # A job in flight: its tiles are refused, it neither fails nor loses its buckets.
    farm.start_worker("a")
    time.sleep(4)
    st = farm.status(queued)
    assert st["state"] not in ("failed", "cancelled"), st
    assert sum(f["done"] for f in st["frames"]) == 0, st
    assert_serving(farm, "tmpfs full, worker sending tiles")
    worker_log = open(os.path.join(root, "worker-a.log")).read()
    assert "data dir full" in worker_log or "not_delivered" in worker_log, \
        "the worker's tiles were not refused: " + worker_log[-2000:]
    os.remove(filler)  # space returns: the coordinator resumes by itself
    wait_state(farm, queued, ("done",), timeout=90)
    out = os.path.join(root, "out")
    os.makedirs(out)
    farm.reyes("fetch", queued, "--wait", cwd=out, timeout=60)
    assert farm_test.read(os.path.join(out, "small.tif")) == ref, "differs from --local"
    later = os.path.join(root, "later")
    os.makedirs(later)
    farm.reyes("submit", scene, "--wait", "-q", cwd=later, timeout=120)
    assert farm_test.read(os.path.join(later, "small.tif")) == ref, "later job differs"
    log = open(os.path.join(root, "coordinator.log")).read()
    assert "terminate" not in log and "Aborted" not in log, log[-3000:]


def test_full_data_dir_refuses_then_resumes(root, scene, ref):
    mnt = os.path.join(root, "tmpfs")
    why = mount_tmpfs(mnt, 48)
    if why:
        print(f"skip: the real full disk (cannot mount a tmpfs: {why}); the reserve flag "
              "test covers the refusal", flush=True)
        return
    try:
        full_tmpfs_scenario(root, scene, ref, mnt)
    finally:
        stop_all()
        unmount(mnt)


def test_reserve_flag_refuses_new_work(root, scene, ref):
    farm = Farm(root, coord_args=["--min-free-mb", str(1 << 30)])  # 1 PiB: never there
    farm.start_coordinator()
    assert_refused_full(farm, scene, "reserve")
    assert_serving(farm, "reserve")
    log = open(os.path.join(root, "coordinator.log")).read()
    assert "terminate" not in log, log


def vm_hwm_mib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    raise AssertionError("no VmHWM")


def test_concurrent_big_uploads_stream(root, scene, ref):
    farm = Farm(root)
    farm.start_coordinator()
    before = vm_hwm_mib(farm.coord.pid)
    uploads = [subprocess.Popen([UPLOAD_TOOL, farm.addr, "put", "200", str(seed)],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
               for seed in (1, 2, 3)]
    farm_test.procs.extend(uploads)  # ended by stop_all whatever happens
    digests = []
    for u in uploads:
        out, err = u.communicate(timeout=120)
        assert u.returncode == 0, err
        digests.append(out.strip())
    peak = vm_hwm_mib(farm.coord.pid)
    print(f"coordinator VmHWM {before:.0f} MiB before, {peak:.0f} MiB after 3 x 200 MiB", flush=True)
    assert peak < before + 150, f"peak {peak:.0f} MiB: blobs are held in memory"
    for d in digests:
        assert os.path.getsize(os.path.join(farm.data, "blobs", d)) == 200 << 20


def test_declared_sizes_are_held_to_the_bytes_received(root, scene, ref):
    farm = Farm(root)
    farm.start_coordinator()
    rc, digest, err = upload(farm, "put", 1, 7)
    assert rc == 0, err
    rc, _, err = upload(farm, "submit", digest, 0)
    assert rc == 1 and err.startswith(f"{INVALID_ARGUMENT} "), err
    assert "declared as 0 bytes but its blob holds 1048576" in err, err
    for lie in (1 << 62, (1 << 63) - 1):
        rc, _, err = upload(farm, "submit", digest, lie)
        assert rc == 1 and err.startswith(f"{INVALID_ARGUMENT} ") and "limit" in err, err
    assert_serving(farm, "after lying manifests")


def main():
    tests = [(n, f) for n, f in sorted(globals().items()) if n.startswith("test_")]
    top = tempfile.mkdtemp(prefix="reyes-disk-full-test-")
    failed = 0
    try:
        scene = write_scene(top)
        failed = farm_test.run_tests(tests, top, scene, local_render(top, scene))
    finally:
        stop_all()
        shutil.rmtree(top, ignore_errors=True)
    print(f"{len(tests) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
