#!/usr/bin/python3
"""Runs bench/error_vs_time.py in its quick mode on two accuracy scenes and checks what it
writes: the CSV (one row per sweep point, error falling as samples rise), the markdown
table, the convergence slopes near stratified theory, and the two PNG plots."""
import csv
import json
import subprocess
import sys
import tempfile
from pathlib import Path

reyes, root = Path(sys.argv[1]), Path(sys.argv[2])
with tempfile.TemporaryDirectory() as tmp:
    out = Path(tmp) / "results"
    p = subprocess.run([sys.executable, str(root / "bench" / "error_vs_time.py"), "--quick",
                        "--reyes", str(reyes), "--out", str(out), "--only", "edges", "transparency"],
                       capture_output=True, text=True, timeout=900)
    print(p.stdout, p.stderr)
    assert p.returncode == 0, "error_vs_time.py failed"
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert len(rows) == 6, f"expected 3 sweep points x 2 scenes, got {len(rows)}"
    for scene in ("edges", "transparency"):
        pts = sorted((int(r["spp"]), float(r["rmse"]), float(r["psnr"]), float(r["render_s"]))
                     for r in rows if r["scene"] == scene)
        assert [p[0] for p in pts] == [1, 4, 16], pts
        rmse = [p[1] for p in pts]
        assert all(a > b for a, b in zip(rmse, rmse[1:])), f"{scene}: RMSE must fall: {rmse}"
        assert all(p[3] > 0 for p in pts), "render times must be measured"
        assert pts[-1][2] > pts[0][2], f"{scene}: PSNR must rise"
    slopes = json.loads((out / "slopes.json").read_text())
    for scene, s in slopes.items():
        assert -1.3 < s < -0.45, f"{scene}: convergence slope {s} far from stratified theory"
    md = (out / "results.md").read_text()
    assert "| edges |" in md and "measured slope" in md
    for png in ("error_vs_time.png", "convergence.png"):
        head = (out / png).read_bytes()[:8]
        assert head == b"\x89PNG\r\n\x1a\n", f"{png} is not a PNG"
print("accuracy tool: ok")
