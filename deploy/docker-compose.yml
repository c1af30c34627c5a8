# A local farm: one coordinator (jobs and tiles on a named volume) and N workers.
#   deploy/compose-up.sh [N]          builds the images (base image made locally) and starts it
#   docker-compose -f deploy/docker-compose.yml up -d --scale worker=N
# Then submit from the host:  reyes submit scene.rib --coordinator 127.0.0.1:7070 --wait
# and watch it at http://127.0.0.1:8080/ (web monitor, /metrics).
version: "3.7"
services:
  coordinator:
    image: reyes-coordinator:latest
    build:
      context: ..
      dockerfile: deploy/docker/Dockerfile.coordinator
    command: ["--lease-timeout", "${REYES_LEASE_TIMEOUT:-5}"]
    environment:
      SOURCE_DATE_EPOCH: "${SOURCE_DATE_EPOCH:-}"
    volumes:
      - farm-data:/data
    ports:
      - "127.0.0.1:${REYES_PORT:-7070}:7070"
      - "127.0.0.1:${REYES_HTTP_PORT:-8080}:8080"
  worker:
    image: reyes-worker:latest
    build:
      context: ..
      dockerfile: deploy/docker/Dockerfile.worker
    command: ["--coordinator", "coordinator:7070", "--threads", "${REYES_WORKER_THREADS:-1}"]
    depends_on:
      - coordinator
    restart: "no"
volumes:
  farm-data:
