#!/usr/bin/env bash
# Brings up the local farm of deploy/docker-compose.yml with N workers (default 3): makes
# the base image if needed, builds the binaries if needed, builds the images, starts it.
#   deploy/compose-up.sh [N]       (down: docker-compose -f deploy/docker-compose.yml down -v)
set -euo pipefail
cd "$(dirname "$0")/.."
n="${1:-3}"
[ -x build/bin/reyes-coordinator ] || { bash deploy/install-deps.sh && cmake -S . -B build -G Ninja && cmake --build build -j "$(nproc)"; }
bash deploy/docker/base-image.sh
docker-compose -f deploy/docker-compose.yml build
docker-compose -f deploy/docker-compose.yml up -d --scale worker="$n"
echo "compose-up: coordinator on 127.0.0.1:${REYES_PORT:-7070}, monitor on http://127.0.0.1:${REYES_HTTP_PORT:-8080}/ with $n workers"
