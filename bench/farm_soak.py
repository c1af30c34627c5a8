#!/usr/bin/env python3
"""Farm soak benchmark (issue 14): N workers (1 thread each) render M small jobs submitted at
once (scenes/farm/spheres.rib in a few camera turns, --bucket-size 8) while workers are killed
(SIGKILL, a replacement started a moment later) and stopped (SIGSTOP for a random while, then
SIGCONT) at random, from a seeded RNG. It reports jobs finished of submitted, images the same
bytes as `reyes render --local`, lease expiries (of disturbed and of undisturbed workers), the
coordinator's peak memory (VmHWM) and its CPU time per finished bucket. A benchmark, not a test:
it asserts nothing and its figures go into issue notes.

usage: farm_soak.py BIN_DIR SCENES_DIR [--workers N] [--jobs M] [--seed S] [--time-limit SECONDS]
                    [--json FILE]    (--help for the rest)"""
import argparse
import json
import os
import random
import shutil
import signal
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "farm"))
from farm_util import FINISHED, SOURCE_DATE_EPOCH, Farm, proc_memory_cpu, spheres_scenes  # noqa: E402


class Chaos:
    """Kills and stops the farm's workers at random. Each worker slot holds one process; a
    killed one is replaced (same slot, a new name) after a short pause. At least `keep`
    workers are left running at any moment."""

    def __init__(self, farm, workers, rng, interval, max_stop, keep=1):
        self.farm, self.rng, self.interval, self.max_stop, self.keep = farm, rng, interval, max_stop, keep
        self.slots = [{"gen": 0, "proc": None, "stopped_until": None, "restart_at": None}
                      for _ in range(workers)]
        self.disturbed = set()  # names of workers that were killed or stopped
        self.kills = self.stops = 0
        self.next_event = time.time() + rng.expovariate(1.0 / interval)
        for i in range(workers):
            self._start(i)

    def _name(self, i):
        return f"w{i}.{self.slots[i]['gen']}"

    def _start(self, i):
        slot = self.slots[i]
        slot["proc"] = self.farm.start_worker(self._name(i), threads=1)
        slot["restart_at"] = None

    def running(self):
        return [i for i, s in enumerate(self.slots)
                if s["proc"] is not None and s["stopped_until"] is None and s["proc"].poll() is None]

    def step(self, now):
        """One look: resumes and replaces what is due, then maybe disturbs one worker."""
        for i, s in enumerate(self.slots):
            if s["stopped_until"] is not None and now >= s["stopped_until"]:
                s["proc"].send_signal(signal.SIGCONT)
                s["stopped_until"] = None
            if s["restart_at"] is not None and now >= s["restart_at"]:
                s["gen"] += 1
                self._start(i)
        if now < self.next_event:
            return
        self.next_event = now + self.rng.expovariate(1.0 / self.interval)
        live = self.running()
        if len(live) <= self.keep:
            return
        i = self.rng.choice(live)
        s = self.slots[i]
        self.disturbed.add(self._name(i))
        if self.rng.random() < 0.5:
            s["proc"].kill()  # SIGKILL, by its pid
            s["proc"].wait(timeout=10)
            s["proc"], s["restart_at"] = None, now + self.rng.uniform(0.5, 3.0)
            self.kills += 1
        else:
            s["proc"].send_signal(signal.SIGSTOP)
            s["stopped_until"] = now + self.rng.uniform(0.5, self.max_stop)
            self.stops += 1

    def resume_all(self):
        for s in self.slots:
            if s["stopped_until"] is not None and s["proc"].poll() is None:
                s["proc"].send_signal(signal.SIGCONT)
                s["stopped_until"] = None


def soak(args, root):
    scenes, variant, refs = spheres_scenes(args.bin, args.scenes, root, args.jobs, samples=args.pixel_samples)
    coord_args = ["--lease-timeout", str(args.lease_timeout)] if args.lease_timeout else []
    lease = args.lease_timeout or 10.0  # the coordinator's default
    farm = Farm(args.bin, root, coord_args=coord_args)
    rng = random.Random(args.seed)
    report = {"workers": args.workers, "jobs_submitted": args.jobs, "seed": args.seed,
              "lease_timeout": lease, "bucket_size": args.bucket_size, "pixel_samples": args.pixel_samples}
    try:
        farm.start_coordinator()
        chaos = Chaos(farm, args.workers, rng, args.interval, args.max_stop or 1.5 * lease)
        t0 = time.time()
        subs = farm.start_submits(scenes, extra=["--bucket-size", str(args.bucket_size)])
        deadline, jobs, last_look, ids = t0 + args.time_limit, {}, 0.0, None
        while time.time() < deadline and farm.coordinator_died() is None:
            now = time.time()
            chaos.step(now)  # from the first submission on
            if ids is None and all(p.poll() is not None for p in subs):
                ids = farm.submit_all(scenes, subs=subs)
            if ids is not None and now - last_look >= 1.0:
                last_look = now
                try:
                    jobs = farm.jobs()
                except Exception:  # a busy coordinator: look again next second
                    pass
                if all(jobs.get(i, {}).get("state") in FINISHED for i in ids):
                    break
            time.sleep(0.1)
        seconds = time.time() - t0
        chaos.resume_all()
        if ids is None:  # the coordinator died, or time ran out, while jobs were submitted
            ids = [p.stdout.read().split()[-1] for p in subs if p.poll() == 0]
        died = farm.coordinator_died()
        hwm, cpu = (0, 0.0) if died else proc_memory_cpu(farm.coord.pid)
        if not died:
            jobs = farm.jobs()
        done = [i for i in ids if jobs.get(i, {}).get("state") == "done"]
        buckets = sum(f["done"] for i in ids for f in jobs.get(i, {}).get("frames", []))
        same = 0
        for n, job in enumerate(ids):
            if job in done and not farm.coordinator_died():
                try:
                    same += farm.fetch(job, os.path.join(root, "out", job), "out.tif") == refs[variant[n]]
                except (AssertionError, OSError) as e:
                    print(f"fetch {job}: {e}", file=sys.stderr)
        by_worker = farm.expiries_by_worker()
        errors = sorted({jobs[i].get("error", "") for i in ids if jobs.get(i, {}).get("state") == "failed"})
        report.update({
            "seconds": round(seconds, 1),
            "jobs_finished": len(done),
            "jobs_failed": sum(jobs.get(i, {}).get("state") == "failed" for i in ids),
            "failure_messages": errors[:5],
            "images_identical": same,
            "buckets_done": buckets,
            "kills": chaos.kills,
            "stops": chaos.stops,
            "lease_expiries": sum(by_worker.values()),
            "lease_expiries_disturbed_workers": sum(n for w, n in by_worker.items() if w in chaos.disturbed),
            "lease_expiries_undisturbed_workers": sum(n for w, n in by_worker.items() if w not in chaos.disturbed),
            "coordinator": died or "alive",
            "coordinator_peak_rss_mib": round(hwm / 1024, 1),
            "coordinator_cpu_seconds": round(cpu, 2),
            "coordinator_cpu_ms_per_bucket": round(1000 * cpu / buckets, 3) if buckets else None,
        })
    finally:
        farm.stop_all()
    return report


def print_table(r):
    rows = [
        ("workers x 1 thread / jobs", f"{r['workers']} / {r['jobs_submitted']} (seed {r['seed']}, "
                                      f"lease timeout {r['lease_timeout']:g}s, buckets {r['bucket_size']} px, "
                                      f"{r['pixel_samples']}x{r['pixel_samples']} samples)"),
        ("wall time", f"{r.get('seconds', 0):.1f} s"),
        ("jobs finished / submitted", f"{r.get('jobs_finished', 0)} / {r['jobs_submitted']}"
                                      f" ({r.get('jobs_failed', 0)} failed)"),
        ("images identical to --local", f"{r.get('images_identical', 0)} / {r.get('jobs_finished', 0)}"),
        ("workers killed / stopped", f"{r.get('kills', 0)} / {r.get('stops', 0)}"),
        ("lease expiries", f"{r.get('lease_expiries', 0)} ({r.get('lease_expiries_disturbed_workers', 0)} of "
                           f"disturbed workers, {r.get('lease_expiries_undisturbed_workers', 0)} of undisturbed)"),
        ("coordinator", r.get("coordinator", "?")),
        ("coordinator peak RSS (VmHWM)", f"{r.get('coordinator_peak_rss_mib', 0)} MiB"),
        ("coordinator CPU per bucket", f"{r.get('coordinator_cpu_ms_per_bucket')} ms "
                                       f"({r.get('coordinator_cpu_seconds', 0)} s / {r.get('buckets_done', 0)} buckets)"),
    ]
    width = max(len(k) for k, _ in rows)
    for k, v in rows:
        print(f"{k:<{width}}  {v}")
    for m in r.get("failure_messages", []):
        print(f"  failed: {m}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bin", help="folder of reyes, reyes-coordinator, reyes-worker")
    ap.add_argument("scenes", help="the scenes folder (uses farm/spheres.rib)")
    ap.add_argument("--workers", type=int, default=6)
    ap.add_argument("--jobs", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--time-limit", type=float, default=900, help="seconds before it stops waiting")
    ap.add_argument("--interval", type=float, default=3.0, help="mean seconds between disturbances")
    ap.add_argument("--max-stop", type=float, default=0, help="longest SIGSTOP (default 1.5 x lease timeout)")
    ap.add_argument("--lease-timeout", type=float, default=0, help="coordinator's --lease-timeout (default: its own)")
    ap.add_argument("--bucket-size", type=int, default=8)
    ap.add_argument("--pixel-samples", type=int, default=4,
                    help="N x N samples (the scene has 2 x 2): longer jobs, more disturbances")
    ap.add_argument("--json", help="also write the figures to this file")
    ap.add_argument("--keep", action="store_true", help="keep the temporary folder (logs, images)")
    args = ap.parse_args()
    args.bin, args.scenes = os.path.abspath(args.bin), os.path.abspath(args.scenes)
    os.environ["SOURCE_DATE_EPOCH"] = SOURCE_DATE_EPOCH
    top = tempfile.mkdtemp(prefix="reyes-farm-soak-")
    try:
        report = soak(args, top)
    finally:
        if args.keep:
            print(f"kept {top}")
        else:
            shutil.rmtree(top, ignore_errors=True)
    print_table(report)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=2)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
