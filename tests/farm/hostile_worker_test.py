#!/usr/bin/env python3
"""Issue 14 items 7, 8 and 12 (watch streams): what a stranger on the Workers port can do.
Forged tiles (from an unregistered worker, or a registered one without a lease, with an
empty lease id) and forged scene failures are refused; the job then renders to the same
bytes as `reyes render --local` and the honest worker is not marked suspect. WatchJob
streams are capped. Real processes on loopback; every wait is bounded.

usage: hostile_worker_test.py BIN_DIR SCENES_DIR FORGE_TOOL"""
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from farm_util import SOURCE_DATE_EPOCH, Farm, end_run, render_local  # noqa: E402

BIN, SCENES, FORGE = sys.argv[1], sys.argv[2], sys.argv[3]
SCENE = os.path.join(SCENES, "farm", "spheres.rib")
os.environ["SOURCE_DATE_EPOCH"] = SOURCE_DATE_EPOCH


def forge(farm, *args):
    r = subprocess.run([FORGE, farm.addr, *args], capture_output=True, text=True, timeout=60)
    return r.returncode, r.stdout.strip() or r.stderr.strip()


def check(failures, ok, what):
    print(f"{'ok' if ok else 'FAIL'}: {what}", flush=True)
    return failures + (not ok)


def forgeries(farm, job):
    """Every forgery must be refused and leave the job untouched."""
    failures = 0
    attempts = [
        ("tile from an unregistered worker", ("complete", job, "0", "0", "0", "0", "16", "16")),
        ("tile from a registered worker without a lease",
         ("complete", job, "0", "0", "0", "0", "16", "16", "--register")),
        ("scene failure from an unregistered worker", ("fail", job, "0", "0")),
        ("scene failure from a registered worker without a lease",
         ("fail", job, "0", "0", "--register")),
    ]
    for what, args in attempts:
        rc, out = forge(farm, *args)
        failures = check(failures, rc == 0 and out.startswith("refused"), f"{what}: {out}")
    st = json.loads(farm.reyes("status", job, "--json", timeout=10).stdout)
    done = sum(f["done"] for f in st["frames"])
    failures = check(failures, st["state"] == "queued" and done == 0 and not st["error"],
                     f"job untouched: {st['state']}, {done} buckets done, error {st['error']!r}")
    return failures


def watch_cap(farm, job):
    """Two watchers fit under --max-watchers 2; a third is refused, and its client says so and
    polls instead (it keeps waiting for the job)."""
    cmd = [os.path.join(BIN, "reyes"), "watch", job, "--coordinator", farm.addr]
    watchers = [subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                for _ in range(2)]
    log_path = os.path.join(farm.root, "third-watcher.log")
    try:
        time.sleep(1.5)
        with open(log_path, "w") as log:
            watchers.append(subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT))
        deadline, text = time.time() + 20, ""
        while time.time() < deadline and "polling" not in text:
            time.sleep(0.2)
            text = open(log_path, errors="replace").read()
        alive = watchers[-1].poll() is None
        return check(0, "too many watchers" in text and alive,
                     f"third watcher refused a stream, polls instead: {text.strip()[:120]!r}")
    finally:
        for w in watchers:
            w.kill()
            w.wait(timeout=10)


def main():
    root = tempfile.mkdtemp(prefix="reyes-hostile-worker-")
    farm = Farm(BIN, root, coord_args=["--max-watchers", "2"], http=True)
    failures, passed = 0, False
    try:
        ref = render_local(BIN, SCENE, os.path.join(root, "ref"), "out.tif")
        farm.start_coordinator()
        job = farm.reyes("submit", SCENE, "--bucket-size", "16", timeout=60).stdout.strip()
        failures += forgeries(farm, job)
        failures += watch_cap(farm, job)
        farm.start_worker("honest")
        farm.wait_finished([job], timeout=120)
        got = farm.fetch(job, os.path.join(root, "out"), "out.tif")
        failures = check(failures, got == ref, "the job renders to the bytes of --local")
        suspect = farm.metrics().get('reyes_workers{suspect="true"}', -1)
        failures = check(failures, suspect == 0, f"no worker marked suspect ({suspect})")
        died = farm.coordinator_died()
        failures = check(failures, died is None, f"coordinator alive ({died})")
        passed = failures == 0
    finally:
        status = end_run(farm, root, passed, failures)
    return status


if __name__ == "__main__":
    sys.exit(main())
