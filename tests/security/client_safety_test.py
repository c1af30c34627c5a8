#!/usr/bin/env python3
"""Hostile names and paths against real processes on loopback (issue 14, items 10-12): a
coordinator and a worker started here, `reyes` clients run here. Scenes whose Display names
are absolute or climb out must not make `reyes fetch` write outside its output folder; names
with newlines, escapes or megabytes are refused at the coordinator's edge and never forge its
log; error texts do not show the coordinator's data dir; a symbolic link inside the scene folder renders on the farm as with --local, one that
leads out is refused with the same message on both. Every wait is bounded; only processes
started here are ended, by their pid.

usage: client_safety_test.py BIN_DIR SCENES_DIR [test-name ...]"""
import json
import os
import subprocess
import sys
import tempfile
import shutil

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "farm"))
import farm_test  # noqa: E402  (Farm, spawn, run_tests; it reads BIN_DIR and SCENES_DIR from argv)

BIN = os.path.abspath(sys.argv[1])
ONLY = sys.argv[3:]
os.environ["SOURCE_DATE_EPOCH"] = "1700000000"  # the same bytes from the farm and --local
SPHERE = "Format 16 16 1\nWorldBegin\nSphere 1 -1 1 360\nWorldEnd\n"


def farm_at(root):
    """A coordinator of this test (ended by farm_test.stop_all, by pid)."""
    farm = farm_test.Farm(root)
    farm.start_coordinator()
    return farm


def submit(farm, scene, *extra):
    return farm.reyes("submit", scene, "-q", *extra).stdout.strip()


def log_of(root, name):
    return open(os.path.join(root, name), errors="replace").read()


def hostile_worker(farm, root, name):
    """A worker with a name farm_test.start_worker could not make a log file of."""
    log = open(os.path.join(root, "worker-hostile.log"), "a")
    return farm_test.spawn([os.path.join(BIN, "reyes-worker"), "--coordinator", farm.addr,
                            "--threads", "1", "--name", name,
                            "--cache-dir", os.path.join(root, "cache-hostile")], log)


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def files_under(folder):
    return sorted(os.path.relpath(os.path.join(d, f), folder)
                  for d, _, fs in os.walk(folder) for f in fs)


def test_hostile_display_names_write_nothing_outside(root):
    """Display "/abs/x.tif" or "+../../x.tif" in a scene: another user's `reyes fetch` refuses
    the name, says why, and writes nothing (inside or out); a relative name inside still works."""
    farm = farm_at(root)
    abs_target = os.path.join(root, "abs-target", "abs.tif")
    farm.start_worker("w")
    cases = [(abs_target, "absolute"), ("../../climbed.tif", "climb")]
    for i, (display, rule) in enumerate(cases):
        scene = os.path.join(root, f"scene{i}", "hostile.rib")
        write(scene, 'Format 16 16 1\nDisplay "ok.tif" "file" "rgba"\n'
                     f'Display "+{display}" "file" "rgba"\nWorldBegin\nSphere 1 -1 1 360\nWorldEnd\n')
        job = submit(farm, scene)
        out = os.path.join(root, f"user{i}", "a", "b", "out")
        os.makedirs(out)
        r = farm.reyes("fetch", job, "--wait", check=False, cwd=out, timeout=120)
        assert r.returncode != 0, f"fetch of {display} succeeded: {r.stderr}"
        assert display in r.stderr and rule in r.stderr and "refused" in r.stderr, r.stderr
        assert files_under(os.path.join(root, f"user{i}")) == [], files_under(os.path.join(root, f"user{i}"))
    assert not os.path.exists(abs_target), "an absolute Display name was written"
    assert not os.path.exists(os.path.join(root, "user1", "climbed.tif")), "a climbing name was written"
    # Relative names inside the output folder, and -o, still work.
    scene = os.path.join(root, "fine", "fine.rib")
    write(scene, 'Format 16 16 1\nDisplay "ok.tif" "file" "rgba"\nDisplay "+sub/dir/z.tif" "file" "rgba"\n'
                 "WorldBegin\nSphere 1 -1 1 360\nWorldEnd\n")
    job = submit(farm, scene)
    out = os.path.join(root, "fine-out")
    os.makedirs(out)
    farm.reyes("fetch", job, "--wait", "-o", "renders/first.tif", cwd=out)
    assert files_under(out) == ["renders/first.tif", "renders/sub/dir/z.tif"], files_under(out)


def test_bad_output_override_is_refused_at_submission(root):
    farm = farm_at(root)
    scene = os.path.join(root, "s.rib")
    write(scene, SPHERE)
    for bad, rule in (("evil\n.tif", "control characters"), ("x" * 300 + ".tif", "at most 255"),
                      ("red\x1b[31m.tif", "control characters")):
        r = farm.reyes("submit", scene, "-q", "-o", bad, check=False)
        assert r.returncode != 0, f"output name {bad[:20]!r} was accepted"
        assert rule in r.stderr and "output" in r.stderr, r.stderr
        assert "\x1b" not in r.stderr and len(r.stderr) < 1000, r.stderr
    st = json.loads(farm.reyes("status", "--json").stdout)
    assert st == [], f"refused submissions made jobs: {st}"


def test_hostile_worker_names_are_refused_and_never_forge_the_log(root):
    farm = farm_at(root)
    forged = "w1\nevent=job_submitted job=forged name=\"x\"\x1b[2J"
    w = hostile_worker(farm, root, forged)
    assert w.wait(timeout=30) == 3, "a worker with a newline in its name must be refused"
    w = hostile_worker(farm, root, "n" * 300)
    assert w.wait(timeout=30) == 3, "a worker with a 300-byte name must be refused"
    worker_log = log_of(root, "worker-hostile.log")
    assert "control characters" in worker_log and "at most 256" in worker_log, worker_log[-2000:]
    log = log_of(root, "coordinator.log")
    lines = log.splitlines()
    assert not any(l.startswith("event=job_submitted job=forged") for l in lines), log[-2000:]
    assert "\x1b" not in log, "an escape sequence reached the coordinator's log"
    assert "n" * 300 not in log, "a long name was logged whole"
    assert "w1\\x0aevent=" in log, log[-2000:]


def test_errors_do_not_show_the_data_dir(root):
    farm = farm_at(root)
    scene = os.path.join(root, "missing.rib")
    write(scene, 'WorldBegin\nReadArchive "parts/none.rib"\nWorldEnd\n')
    r = farm.reyes("submit", scene, "--wait", "-q", check=False)
    assert r.returncode != 0 and "not found" in r.stderr, r.stderr
    job = farm.reyes("status", "--json").stdout
    for text in (r.stderr, job):
        assert farm.data not in text and os.path.realpath(farm.data) not in text, text
        assert "/scenes/" not in text, text


def test_symlinks_same_rule_on_the_farm_and_locally(root):
    farm = farm_at(root)
    farm.start_worker("w")
    folder = os.path.join(root, "scene")
    write(os.path.join(folder, "world.rib"), "Sphere 1 -1 1 360\n")
    os.symlink("world.rib", os.path.join(folder, "alias.rib"))
    write(os.path.join(root, "secret.rib"), "Sphere 1 -1 1 360\n")
    os.symlink(os.path.join(root, "secret.rib"), os.path.join(folder, "out.rib"))
    main = os.path.join(folder, "main.rib")
    for archive, ok in (("alias.rib", True), ("out.rib", False)):
        write(main, f'Format 16 16 1\nWorldBegin\nReadArchive "{archive}"\nWorldEnd\n')
        local_dir, farm_dir = os.path.join(root, f"local-{archive}"), os.path.join(root, f"farm-{archive}")
        os.makedirs(local_dir)
        os.makedirs(farm_dir)
        lr = subprocess.run([os.path.join(BIN, "reyes"), "render", main, "--local", "-q", "-o", "x.tif"],
                            cwd=local_dir, capture_output=True, text=True, timeout=120)
        fr = farm.reyes("submit", main, "--wait", "-q", "-o", "x.tif", check=False, cwd=farm_dir)
        if ok:
            assert lr.returncode == 0 and fr.returncode == 0, (lr.stderr, fr.stderr)
            assert open(os.path.join(local_dir, "x.tif"), "rb").read() == \
                open(os.path.join(farm_dir, "x.tif"), "rb").read(), "the farm's image differs"
        else:
            message = f'main.rib:3: ReadArchive: "{archive}" is outside the scene\'s folder; refused'
            assert lr.returncode != 0 and message in lr.stderr, lr.stderr
            assert fr.returncode != 0 and message in fr.stderr, fr.stderr


def main():
    tests = [(n, f) for n, f in sorted(globals().items()) if n.startswith("test_")]
    if ONLY:
        tests = [(n, f) for n, f in tests if n in ONLY]
    top = tempfile.mkdtemp(prefix="reyes-client-safety-")
    try:
        failed = farm_test.run_tests(tests, top)  # a folder each, log tails, every process ended
    finally:
        farm_test.stop_all()
        shutil.rmtree(top, ignore_errors=True)
    print(f"{len(tests) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
