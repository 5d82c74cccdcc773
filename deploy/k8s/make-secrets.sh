#!/usr/bin/env bash
# The two Secrets deploy/k8s/graindemd.yaml mounts: graindemd-token (a random 256-bit bearer
# token) and graindemd-tls (a self-signed certificate, valid 825 days, for graindemd,
# graindemd.NAMESPACE.svc and localhost). Prints them as YAML for `kubectl apply -f -`.
#   deploy/k8s/make-secrets.sh [--namespace NS] | kubectl apply -f -
#   deploy/k8s/make-secrets.sh --files DIR   writes DIR/tls/tls.{crt,key} and DIR/token/token
#                                            (for docker run -v, deploy/Dockerfile)
# Clients need the certificate (--tls-ca tls.crt) and the token (--token or GRAINDEM_TOKEN).
set -euo pipefail
namespace=default
files=""
while [ $# -gt 0 ]; do
  case "$1" in
    --namespace) namespace="$2"; shift 2 ;;
    --files) files="$2"; shift 2 ;;
    *) echo "usage: $0 [--namespace NS] [--files DIR]" >&2; exit 2 ;;
  esac
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
openssl rand -hex 32 > "$work/token"
openssl req -x509 -newkey rsa:2048 -nodes -days 825 -subj /CN=graindemd \
  -keyout "$work/tls.key" -out "$work/tls.crt" \
  -addext "subjectAltName=DNS:graindemd,DNS:graindemd.$namespace.svc,DNS:localhost,IP:127.0.0.1" \
  2>/dev/null
if [ -n "$files" ]; then
  install -d -m 0755 "$files/tls" "$files/token"
  install -m 0644 "$work/tls.crt" "$files/tls/tls.crt"
  install -m 0600 "$work/tls.key" "$files/tls/tls.key"
  install -m 0600 "$work/token" "$files/token/token"
  echo "wrote $files/tls/tls.crt, $files/tls/tls.key and $files/token/token" >&2
  exit 0
fi
b64() { base64 -w0 < "$1"; }
cat <<YAML
apiVersion: v1
kind: Secret
metadata:
  name: graindemd-token
  namespace: $namespace
type: Opaque
data:
  token: $(b64 "$work/token")
---
apiVersion: v1
kind: Secret
metadata:
  name: graindemd-tls
  namespace: $namespace
type: kubernetes.io/tls
data:
  tls.crt: $(b64 "$work/tls.crt")
  tls.key: $(b64 "$work/tls.key")
YAML
