#!/usr/bin/python3
"""deploy/k8s cannot be applied here (no cluster, no registry), so what can be checked is
checked: every manifest is well-formed YAML of the expected kinds; the images are the ones
docker-compose builds; the ports agree with the Dockerfiles' EXPOSE and the compose file;
the workers point at the coordinator's Service and gRPC port; the coordinator keeps its
data on a persistent volume; every mounted volume is declared.

usage: k8s_manifests_test.py REPO_ROOT"""
import re
import sys
from pathlib import Path

import yaml

root = Path(sys.argv[1])
k8s = root / "deploy" / "k8s"
docs = {}
for f in sorted(k8s.glob("*.yaml")):
    for d in yaml.safe_load_all(f.read_text()):
        assert isinstance(d, dict), f"{f.name}: not a mapping"
        if f.name == "kustomization.yaml":
            for r in d["resources"]:
                assert (k8s / r).is_file(), f"kustomization lists a missing file {r}"
            continue
        assert "apiVersion" in d and "kind" in d and "name" in d.get("metadata", {}), f.name
        docs[(d["kind"], d["metadata"]["name"])] = d
assert ("StatefulSet", "reyes-coordinator") in docs and ("Deployment", "reyes-worker") in docs
assert ("Service", "reyes-coordinator") in docs and ("Secret", "reyes-farm") in docs

compose = yaml.safe_load((root / "deploy" / "docker-compose.yml").read_text())
images = {name: s["image"] for name, s in compose["services"].items()}


def exposed(dockerfile):
    text = (root / "deploy" / "docker" / dockerfile).read_text()
    return {int(p) for line in re.findall(r"^EXPOSE (.*)$", text, re.M) for p in line.split()}


def container(kind, name):
    spec = docs[(kind, name)]["spec"]["template"]["spec"]
    assert len(spec["containers"]) == 1
    c = spec["containers"][0]
    mounted = {m["name"] for m in c.get("volumeMounts", [])}
    declared = {v["name"] for v in spec.get("volumes", [])}
    declared |= {t["metadata"]["name"] for t in docs[(kind, name)]["spec"].get("volumeClaimTemplates", [])}
    assert mounted <= declared, f"{name}: mounts {mounted - declared} that are not declared"
    return c


coord = container("StatefulSet", "reyes-coordinator")
worker = container("Deployment", "reyes-worker")
assert coord["image"] == images["coordinator"], (coord["image"], images["coordinator"])
assert worker["image"] == images["worker"], (worker["image"], images["worker"])
coord_ports = {p["containerPort"] for p in coord["ports"]}
assert coord_ports == exposed("Dockerfile.coordinator"), coord_ports
assert {p["containerPort"] for p in worker["ports"]} == exposed("Dockerfile.worker")
compose_ports = {int(p.split(":")[-1]) for p in compose["services"]["coordinator"]["ports"]}
assert compose_ports == coord_ports, (compose_ports, coord_ports)
svc = docs[("Service", "reyes-coordinator")]["spec"]
assert svc["selector"] == docs[("StatefulSet", "reyes-coordinator")]["spec"]["selector"]["matchLabels"]
svc_ports = {p["name"]: p["port"] for p in svc["ports"]}
args = worker["args"]
target = args[args.index("--coordinator") + 1]
host, port = target.rsplit(":", 1)
assert host == "reyes-coordinator" and int(port) == svc_ports["grpc"], target
compose_target = compose["services"]["worker"]["command"]
assert compose_target[compose_target.index("--coordinator") + 1].endswith(":" + port)
claims = docs[("StatefulSet", "reyes-coordinator")]["spec"]["volumeClaimTemplates"]
assert any(m["mountPath"] == "/data" and m["name"] == claims[0]["metadata"]["name"]
           for m in coord["volumeMounts"]), "the coordinator's /data is not on its volume claim"
for flag in ("--token-file", "--tls-ca"):
    assert flag in args, f"workers should use {flag}"
print(f"k8s manifests: {len(docs)} objects consistent with compose and the Dockerfiles")
