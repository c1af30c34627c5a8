#!/usr/bin/python3
"""Image error against run time, per scene of scenes/accuracy/.

For each scene: renders a dense reference (many pixel samples, fine shading rate), then a
sweep of PixelSamples x ShadingRate; records the render time (best of --repeat runs, as the
renderer's --stats reports it) and the error against the reference (RMSE, relMSE with
epsilon 0.01, PSNR; `reyes compare`); writes results.csv, results.md and two plots
(error_vs_time.png, convergence.png) into the folder it names at the end.

The convergence slope is the least-squares slope of log RMSE against log samples per pixel
at the reference's shading rate (so only sampling error is left). Stratified (jittered)
sampling of an integrand with edges in d dimensions has variance ~ N^-(1 + 1/d), so RMSE
~ N^-(1/2 + 1/(2d)): -0.75 for pixel area alone (d = 2), -0.67 with motion blur (time,
d = 3), -0.625 with depth of field (lens, d = 4); smooth integrands converge faster.

  bench/error_vs_time.py [--reyes build/bin/reyes] [--out DIR] [--quick]
"""
import argparse
import csv
import datetime
import json
import math
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
def theory_slope(scene):
    """RMSE slope of stratified sampling at edges in the scene's sample dimensions."""
    text = scene.read_text(errors="replace")
    d = 2 + ("MotionBegin" in text) + 2 * ("DepthOfField" in text)
    return -(0.5 + 1.0 / (2 * d)), d

FULL = {"ref_samples": 32, "ref_rate": 0.25, "samples": [1, 2, 3, 4, 6, 8],
        "rates": [4.0, 1.0, 0.25], "repeat": 3}
QUICK = {"ref_samples": 12, "ref_rate": 1.0, "samples": [1, 2, 4], "rates": [1.0], "repeat": 1}


def render(reyes, scene, out, samples, rate, threads):
    """Renders one image; returns (render seconds from --stats, wall seconds)."""
    cmd = [str(reyes), "render", "--local", "-q", "--stats", "--threads", str(threads),
           "--pixel-samples", str(samples), "--shading-rate", repr(rate), str(scene), "-o", str(out)]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"error_vs_time: {' '.join(cmd)} failed:\n{p.stderr}")
    m = re.search(r"frame \d+: ([0-9.]+)s", p.stderr)
    if not m:
        sys.exit(f"error_vs_time: no render time in the output of {' '.join(cmd)}:\n{p.stderr}")
    return float(m.group(1)), wall


def compare(reyes, image, ref):
    p = subprocess.run([str(reyes), "compare", "--json", str(image), str(ref)],
                       capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        sys.exit(f"error_vs_time: compare {image} {ref} failed:\n{p.stderr}")
    e = json.loads(p.stdout)
    if e["psnr"] is None:
        e["psnr"] = math.inf
    return e


def slope(xs, ys):
    """Least-squares slope of log y against log x (points with y > 0)."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if y > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx > 0 else float("nan")


def plot(rows, scenes, out_dir, cfg, theory):
    """theory: scene -> (stratified slope at edges, sample dimensions), drawn beside the data."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(scenes)
    cols = min(3, n)
    nrows = (n + cols - 1) // cols
    for kind in ("time", "spp"):
        fig, axes = plt.subplots(nrows, cols, figsize=(4.2 * cols, 3.4 * nrows), squeeze=False)
        for ax, scene in zip(axes.flat, scenes):
            for rate in cfg["rates"]:
                pts = [r for r in rows if r["scene"] == scene and r["shading_rate"] == rate]
                xs = [r["render_s"] if kind == "time" else r["spp"] for r in pts]
                ax.loglog(xs, [r["rmse"] for r in pts], "o-", label=f"ShadingRate {rate:g}")
                if kind == "time":
                    for r in pts:
                        ax.annotate(str(r["spp"]), (r["render_s"], r["rmse"]), fontsize=6,
                                    xytext=(2, 2), textcoords="offset points")
            if kind == "spp":
                pts = [r for r in rows if r["scene"] == scene and r["shading_rate"] == cfg["ref_rate"]]
                if pts:
                    x0, y0 = pts[0]["spp"], pts[0]["rmse"]
                    xs = [r["spp"] for r in pts]
                    k = theory[scene][0]
                    ax.loglog(xs, [y0 * (x / x0) ** k for x in xs], "k--", lw=0.8,
                              label=f"theory N^{k:.3g}")
            ax.set_title(scene, fontsize=9)
            ax.set_xlabel("render seconds" if kind == "time" else "samples per pixel", fontsize=8)
            ax.set_ylabel("RMSE", fontsize=8)
            ax.tick_params(labelsize=7)
            ax.grid(True, which="both", lw=0.3)
            ax.legend(fontsize=6)
        for ax in list(axes.flat)[n:]:
            ax.axis("off")
        fig.tight_layout()
        name = "error_vs_time.png" if kind == "time" else "convergence.png"
        fig.savefig(out_dir / name, dpi=110)
        plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reyes", default=str(ROOT / "build" / "bin" / "reyes"))
    ap.add_argument("--scenes", default=str(ROOT / "scenes" / "accuracy"))
    ap.add_argument("--out", help="results folder (default accuracy-results/<date-time>)")
    ap.add_argument("--only", nargs="*", help="scene names (stems) to run")
    ap.add_argument("--threads", type=int, default=1, help="render threads (1: least noise)")
    ap.add_argument("--quick", action="store_true", help="a small sweep (for tests)")
    ap.add_argument("--no-plot", action="store_true")
    ap.add_argument("--report", metavar="DIR",
                    help="only rewrite results.md and the plots from DIR/results.csv")
    args = ap.parse_args()
    cfg = QUICK if args.quick else FULL
    if args.report:
        d = Path(args.report)
        rows = read_rows(d / "results.csv")
        names = sorted({r["scene"] for r in rows})
        files = [Path(args.scenes) / f"{n}.rib" for n in names]
        report(rows, files, d, cfg, d.name, args.threads, not args.no_plot)
        return
    if cfg["ref_rate"] not in cfg["rates"]:
        sys.exit("error_vs_time: the reference shading rate must be one of the swept rates")
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    out_dir = Path(args.out) if args.out else ROOT / "accuracy-results" / stamp
    out_dir.mkdir(parents=True, exist_ok=True)
    scene_files = sorted(Path(args.scenes).glob("*.rib"))
    if args.only:
        scene_files = [s for s in scene_files if s.stem in args.only]
    if not scene_files:
        sys.exit(f"error_vs_time: no scenes in {args.scenes}")

    rows = []
    for scene in scene_files:
        ref = out_dir / f"{scene.stem}.ref.exr"
        ref_t, _ = render(args.reyes, scene, ref, cfg["ref_samples"], cfg["ref_rate"], args.threads)
        print(f"{scene.stem}: reference {cfg['ref_samples']}x{cfg['ref_samples']} samples, "
              f"ShadingRate {cfg['ref_rate']:g}: {ref_t:.2f} s", flush=True)
        for rate in cfg["rates"]:
            for n in cfg["samples"]:
                img = out_dir / f"{scene.stem}.ps{n}.sr{rate:g}.exr"
                times = [render(args.reyes, scene, img, n, rate, args.threads)
                         for _ in range(cfg["repeat"])]
                e = compare(args.reyes, img, ref)
                rows.append({"scene": scene.stem, "pixel_samples": n, "spp": n * n,
                             "shading_rate": rate, "render_s": min(t[0] for t in times),
                             "wall_s": min(t[1] for t in times), "rmse": e["rmse"],
                             "relmse": e["relmse"], "psnr": e["psnr"]})
                img.unlink()
                r = rows[-1]
                print(f"  {n}x{n} ShadingRate {rate:g}: {r['render_s']:.3f} s  RMSE {r['rmse']:.5f}"
                      f"  relMSE {r['relmse']:.3g}  PSNR {r['psnr']:.2f}", flush=True)

    with open(out_dir / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    report(rows, scene_files, out_dir, cfg, stamp, args.threads, not args.no_plot)


def read_rows(csv_path):
    rows = []
    for r in csv.DictReader(open(csv_path)):
        for k in ("pixel_samples", "spp"):
            r[k] = int(r[k])
        for k in ("shading_rate", "render_s", "wall_s", "rmse", "relmse", "psnr"):
            r[k] = float(r[k])
        rows.append(r)
    return rows


def report(rows, scene_files, out_dir, cfg, stamp, threads, plots):
    """Writes results.md, slopes.json and the plots from the measured rows."""
    scenes = [s.stem for s in scene_files]
    slopes = {}
    for s in scenes:
        pts = [r for r in rows if r["scene"] == s and r["shading_rate"] == cfg["ref_rate"]]
        slopes[s] = slope([r["spp"] for r in pts], [r["rmse"] for r in pts])
    md = [f"# Error against run time ({stamp})", "",
          f"Reference: {cfg['ref_samples']}x{cfg['ref_samples']} pixel samples at ShadingRate "
          f"{cfg['ref_rate']:g}. Render time: best of {cfg['repeat']}, {threads} thread(s), "
          "as `reyes render --stats` reports it (parse and image write excluded).", "",
          "## Convergence (RMSE against samples per pixel, at the reference shading rate)", "",
          "| scene | sample dimensions | measured slope | stratified theory at edges |",
          "| --- | --- | --- | --- |"]
    theory = {s.stem: theory_slope(s) for s in scene_files}
    md += [f"| {s} | {theory[s][1]} | {slopes[s]:.2f} | {theory[s][0]:.3f} |" for s in scenes]
    md += ["", "## All runs", "",
           "| scene | PixelSamples | spp | ShadingRate | render s | RMSE | relMSE | PSNR dB |",
           "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    md += [f"| {r['scene']} | {r['pixel_samples']} | {r['spp']} | {r['shading_rate']:g} | "
           f"{r['render_s']:.3f} | {r['rmse']:.5f} | {r['relmse']:.3g} | {r['psnr']:.2f} |"
           for r in rows]
    (out_dir / "results.md").write_text("\n".join(md) + "\n")
    (out_dir / "slopes.json").write_text(json.dumps(slopes, indent=1) + "\n")
    if plots:
        plot(rows, scenes, out_dir, cfg, theory)
    for s in scenes:
        print(f"{s}: convergence slope {slopes[s]:.2f} (stratified theory at edges "
              f"{theory[s][0]:.3f}, {theory[s][1]} dimensions)")
    print(f"results in {out_dir}")


if __name__ == "__main__":
    main()
