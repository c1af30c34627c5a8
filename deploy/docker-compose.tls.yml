# TLS and bearer tokens for the compose farm, over docker-compose.yml:
#   deploy/compose-up.sh --tls 3      (makes deploy/certs with deploy/make-certs.sh first)
# Clients then need the CA and the token:
#   REYES_TOKEN=$(cat deploy/certs/token) reyes submit scene.rib --coordinator 127.0.0.1:7070 \
#     --tls-ca deploy/certs/ca.pem --wait
version: "3.7"
services:
  coordinator:
    command: ["--lease-timeout", "${REYES_LEASE_TIMEOUT:-5}", "--token-file", "/certs/token",
              "--tls-cert", "/certs/coordinator.pem", "--tls-key", "/certs/coordinator.key"]
    volumes:
      - ./certs:/certs:ro
  worker:
    command: ["--coordinator", "coordinator:7070", "--threads", "${REYES_WORKER_THREADS:-1}",
              "--token-file", "/certs/token", "--tls-ca", "/certs/ca.pem"]
    volumes:
      - ./certs:/certs:ro
