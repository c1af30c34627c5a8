#!/usr/bin/env bash
# Brings up the local farm of deploy/docker-compose.yml with N workers (default 3): makes
# the base image if needed, builds the binaries if needed, builds the images, starts it.
# With --tls: TLS and a bearer token (deploy/docker-compose.tls.yml), with a CA,
# certificates and a token made in deploy/certs by deploy/make-certs.sh.
#   deploy/compose-up.sh [--tls] [N]   (down: docker-compose -f deploy/docker-compose.yml down -v)
set -euo pipefail
cd "$(dirname "$0")/.."
files=(-f deploy/docker-compose.yml)
if [ "${1:-}" = "--tls" ]; then
  shift
  bash deploy/make-certs.sh deploy/certs
  # The containers run as uid 999: let them read the keys (a local test farm only).
  chmod 644 deploy/certs/*.key deploy/certs/token
  files+=(-f deploy/docker-compose.tls.yml)
fi
n="${1:-3}"
[ -x build/bin/reyes-coordinator ] || { bash deploy/install-deps.sh && cmake -S . -B build -G Ninja && cmake --build build -j "$(nproc)"; }
bash deploy/docker/base-image.sh
docker-compose "${files[@]}" build
docker-compose "${files[@]}" up -d --scale worker="$n"
echo "compose-up: coordinator on 127.0.0.1:${REYES_PORT:-7070}, monitor on http://127.0.0.1:${REYES_HTTP_PORT:-8080}/ with $n workers"
