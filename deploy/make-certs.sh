#!/usr/bin/env bash
# Makes a private CA and certificates for a farm, into DIR (default deploy/certs):
#   ca.pem ca.key                  the CA (keep ca.key away from the farm)
#   coordinator.pem coordinator.key  server certificate for names "coordinator", "localhost"
#                                    and 127.0.0.1, plus any extra names given
#   worker.pem worker.key          a client certificate, for mutual TLS (--tls-client-ca)
#   client.pem client.key          a client certificate for the reyes CLI under mutual TLS
# and a random bearer token in token (for --token-file). Existing files are kept.
#   deploy/make-certs.sh [DIR] [extra DNS names...]
set -euo pipefail
dir="${1:-$(dirname "$0")/certs}"
shift || true
mkdir -p "$dir"
cd "$dir"
days=825
if [ ! -f ca.pem ]; then
  openssl req -x509 -newkey rsa:2048 -nodes -keyout ca.key -out ca.pem -days "$days" \
    -subj "/CN=reyes farm CA" -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,keyCertSign,cRLSign" 2>/dev/null
fi
san="DNS:coordinator,DNS:localhost,IP:127.0.0.1"
for n in "$@"; do san="$san,DNS:$n"; done
issue() {  # name CN extendedKeyUsage [SAN]
  [ -f "$1.pem" ] && return 0
  openssl req -newkey rsa:2048 -nodes -keyout "$1.key" -out "$1.csr" -subj "/CN=$2" 2>/dev/null
  {
    echo "basicConstraints=CA:FALSE"
    echo "keyUsage=critical,digitalSignature,keyEncipherment"
    echo "extendedKeyUsage=$3"
    [ -n "${4:-}" ] && echo "subjectAltName=$4"
  } > "$1.ext"
  openssl x509 -req -in "$1.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -out "$1.pem" \
    -days "$days" -extfile "$1.ext" 2>/dev/null
  rm -f "$1.csr" "$1.ext"
}
issue coordinator coordinator serverAuth "$san"
issue worker reyes-worker clientAuth
issue client reyes-client clientAuth
[ -f token ] || openssl rand -hex 24 > token
chmod 600 ./*.key token
echo "make-certs: CA, coordinator, worker and client certificates and a token in $PWD"
