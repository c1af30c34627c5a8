#!/usr/bin/env python3
"""Farm load tests with real processes on loopback (issue 14):

  test_load_many_small_jobs: W workers x 1 thread and M small jobs (scenes/farm/spheres.rib,
    320x240, --bucket-size 8: 1200 buckets each) submitted at once, default coordinator flags.
    Every job must finish, every image must be the same bytes as `reyes render --local`, no
    lease may expire (healthy workers keep theirs), and the coordinator must still be alive.
  test_expiry_with_other_leases_held: `--max-attempts 1 --lease-timeout 1`; one worker takes
    several leases of one job and is stopped (SIGSTOP). The first lease to expire fails the
    job while the job's other leases are still held; the coordinator must survive that, answer
    `reyes status`, and report the job failed with the attempts message.

usage: load_test.py BIN_DIR SCENES_DIR [--workers N] [--jobs M] [test-name ...]"""
import argparse
import json
import os
import shutil
import signal
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import farm_test  # noqa: E402  (its run_tests; it reads BIN_DIR and SCENES_DIR from argv, as here)
from farm_util import SOURCE_DATE_EPOCH, Farm, proc_memory_cpu, read, scene_variant, spheres_scenes  # noqa: E402


def test_load_many_small_jobs(root, args):
    scenes, variant, refs = spheres_scenes(args.bin, args.scenes, root, args.jobs)
    farm = Farm(args.bin, root, http=True)  # default flags: lease timeout, attempts
    try:
        farm.start_coordinator()
        t0 = time.time()
        ids = farm.submit_all(scenes, extra=["--bucket-size", "8"])  # all at once, then the workers
        for i in range(args.workers):
            farm.start_worker(f"w{i}", threads=1)
        out = os.path.join(root, "out")
        ended = farm.wait_fetchers(farm.start_fetchers(ids, out, "out.tif"), timeout=args.timeout)
        seconds = time.time() - t0
        died = farm.coordinator_died()
        hwm, cpu = proc_memory_cpu(farm.coord.pid) if died is None else (0, 0.0)
        jobs = farm.jobs() if died is None else {}
        done = [i for i in ids if jobs.get(i, {}).get("state") == "done"]
        buckets = sum(f["done"] for j in jobs.values() for f in j["frames"])
        expired = farm.expiries()
        print(f"  {args.workers} workers, {len(ids)} jobs: {len(done)} done in {seconds:.1f}s, "
              f"{expired} lease expiries, coordinator "
              f"{'alive' if died is None else died}, peak RSS {hwm / 1024:.0f} MiB, "
              f"{1000 * cpu / max(1, buckets):.2f} ms CPU per bucket ({buckets} buckets)", flush=True)
        failed = {i: jobs[i].get("error", "") for i in ids if jobs.get(i, {}).get("state") == "failed"}
        assert died is None, f"the coordinator died: {died}"
        assert expired == 0, f"{expired} leases of healthy workers expired"
        assert not failed, f"{len(failed)} jobs failed, e.g. {next(iter(failed.values()))}"
        assert len(done) == len(ids), f"only {len(done)} of {len(ids)} jobs finished in {args.timeout}s"
        bad = [job for job in ids if ended.get(job, (None,))[0] != 0]
        assert not bad, f"{len(bad)} fetches failed, e.g. {bad[0]}: {ended.get(bad[0])}"
        same = sum(read(os.path.join(out, job, "out.tif")) == refs[variant[n]] for n, job in enumerate(ids))
        assert same == len(ids), f"{len(ids) - same} of {len(ids)} images differ from the local render"
        assert farm.coordinator_died() is None, f"the coordinator died: {farm.coordinator_died()}"
        farm.reyes("status", timeout=30)
    finally:
        farm.stop_all()


def tiny_frames_scene(scenes_dir, folder, frames):
    """The spheres as `frames` frames of 32x32 pixels with many samples: with 16-pixel buckets a
    frame is 4 slow buckets, so a worker with 4 threads takes one lease per frame, three at
    once (leases never span frames)."""
    text = open(os.path.join(scenes_dir, "farm", "spheres.rib")).read()
    head, world = text.split("WorldBegin", 1)
    head = head.replace("Format 320 240 1", "Format 32 32 1").replace("PixelSamples 2 2", "PixelSamples 12 12")
    head = head.replace("ShadingRate 1", "ShadingRate 0.1")
    head = head.replace('Display "spheres.tif" "file" "rgba"\n', "")
    camera_at = head.index("Projection")
    options, camera = head[:camera_at], head[camera_at:]
    body = "".join(f'FrameBegin {n}\nDisplay "tiny.{n:04d}.tif" "file" "rgba"\n{scene_variant(camera, 10 * n)}'
                   f"WorldBegin{world.rstrip()}\nFrameEnd\n" for n in range(1, frames + 1))
    path = os.path.join(folder, "tiny-frames.rib")
    with open(path, "w") as f:
        f.write(options + body)
    return path


def leases_held(farm):
    """The coordinator's reyes_leases gauge (-1 when /metrics does not answer)."""
    try:
        return int(farm.metrics().get("reyes_leases", 0))
    except OSError:
        return -1


def test_expiry_with_other_leases_held(root, args):
    scene = tiny_frames_scene(args.scenes, root, frames=8)
    farm = Farm(args.bin, root, coord_args=["--max-attempts", "1", "--lease-timeout", "1"], http=True)
    try:
        farm.start_coordinator()
        job = farm.submit_all([scene], extra=["--bucket-size", "16"])[0]
        worker = farm.start_worker("silent", threads=4)
        deadline, held = time.time() + 60, 0
        while time.time() < deadline and worker.poll() is None and farm.coordinator_died() is None:
            held = leases_held(farm)
            if held >= 3:  # as in the issue: three leases, then silence
                break
            time.sleep(0.01)
        worker.send_signal(signal.SIGSTOP)
        t_stop = time.time()
        held = leases_held(farm)  # what it still holds, stopped
        assert held >= 2, f"the worker held {held} leases when stopped: the case needs two or more"
        st = {}
        while time.time() < t_stop + 15 and farm.coordinator_died() is None:
            r = farm.reyes("status", job, "--json", check=False, timeout=10)
            st = json.loads(r.stdout) if r.returncode == 0 else st
            if st.get("state") == "failed":
                break
            time.sleep(0.1)
        time.sleep(1.0)  # the expiry loop keeps running: give a crash the time to happen
        died = farm.coordinator_died()
        print(f"  worker stopped holding {held} leases; after {time.time() - t_stop:.1f}s: coordinator "
              f"{'alive' if died is None else died}, {farm.expiries()} expiries logged, "
              f"job {st.get('state', '?')}", flush=True)
        assert died is None, f"the coordinator died when the job failed by lease expiry: {died}"
        assert st.get("state") == "failed", f"the job should have failed by expiry: {st}"
        assert "failed 1 times (limit 1)" in st.get("error", ""), st.get("error")
        worker.send_signal(signal.SIGCONT)  # its stale tiles and heartbeats for a failed job
        time.sleep(2.0)
        assert farm.coordinator_died() is None, f"the coordinator died on stale tiles: {farm.coordinator_died()}"
        assert "failed" in farm.reyes("status", job, timeout=30).stdout
    finally:
        farm.stop_all()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bin")
    ap.add_argument("scenes")
    ap.add_argument("--workers", type=int, default=24, help="workers (1 thread each) in the load test")
    ap.add_argument("--jobs", type=int, default=16, help="jobs submitted at once in the load test")
    ap.add_argument("--timeout", type=float, default=300, help="seconds the load test waits for its jobs")
    ap.add_argument("--keep", action="store_true", help="keep the temporary folder (logs, images)")
    ap.add_argument("only", nargs="*", help="test names to run (default: all)")
    args = ap.parse_intermixed_args()
    args.bin, args.scenes = os.path.abspath(args.bin), os.path.abspath(args.scenes)
    os.environ["SOURCE_DATE_EPOCH"] = SOURCE_DATE_EPOCH
    tests = [(n, f) for n, f in sorted(globals().items()) if n.startswith("test_")]
    if args.only:
        tests = [(n, f) for n, f in tests if n in args.only]
    top = tempfile.mkdtemp(prefix="reyes-load-test-")
    try:
        failed = farm_test.run_tests(tests, top, args)  # a folder each, log tails, sanitizer reports
    finally:
        if args.keep:
            print(f"kept {top}")
        else:
            shutil.rmtree(top, ignore_errors=True)
    print(f"{len(tests) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
