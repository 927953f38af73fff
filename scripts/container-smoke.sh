#!/usr/bin/env bash
# The container image, run for real: a server container (its database on a volume) and an island container on
# the host network, a job submitted from the host's cgpip, the health check, the dashboard's /metrics, and both
# stopped with SIGTERM.
#
# Usage: scripts/container-smoke.sh IMAGE path/to/cgpip
#   ENGINE="podman --runtime runc --cgroup-manager cgroupfs" where crun cannot run (cgroups in hybrid mode);
#   ENGINE=docker works the same. Build the image first (docs/cluster.md, "Container image").
set -u -o pipefail
IMAGE=${1:?usage: $0 IMAGE path/to/cgpip}
CGPIP=$(readlink -f "${2:?usage: $0 IMAGE path/to/cgpip}")
read -r -a E <<< "${ENGINE:-podman}"
D=${CGPIP_CONTAINER_DOMAIN:-61}
WORK=$(mktemp -d)
fail() { echo "FAIL: $*" >&2; exit 1; }
cleanup() {
  "${E[@]}" rm -f cgpip-smoke-server cgpip-smoke-island > /dev/null 2>&1
  "${E[@]}" volume rm -f cgpip-smoke-data > /dev/null 2>&1
  rm -rf "$WORK"
}
trap cleanup EXIT
cleanup
mkdir -p "$WORK"

echo "image user: $("${E[@]}" run --rm --entrypoint id "$IMAGE")"
PORT=${CGPIP_CONTAINER_HTTP_PORT:-18099}
"${E[@]}" run -d --name cgpip-smoke-server --network host -v cgpip-smoke-data:/var/lib/cgpip -e CGPIP_DOMAIN="$D" \
  "$IMAGE" server --db /var/lib/cgpip/jobs.db --domain "$D" --http "127.0.0.1:$PORT" > /dev/null || fail "server container"
"${E[@]}" run -d --name cgpip-smoke-island --network host -e CGPIP_DOMAIN="$D" \
  "$IMAGE" island --threads 2 --cache-mb 64 --domain "$D" > /dev/null || fail "island container"
sleep 3
"${E[@]}" healthcheck run cgpip-smoke-server > /dev/null 2>&1 && echo "server container: healthy" ||
  fail "the server container's health check failed"
"$CGPIP" demo-scenes --out "$WORK/scenes" --train 6 --validation 4 > /dev/null || fail "demo-scenes"
job=$("$CGPIP" submit "$WORK/scenes" --name container --max-evals 6000 --graph-length 30 --resize 160x120 \
  --domain "$D" --timeout 30 2> /dev/null) || fail "cgpip submit"
timeout 240 "$CGPIP" wait "$job" --domain "$D" > /dev/null 2>&1 || fail "cgpip wait $job"
"$CGPIP" status "$job" --domain "$D" | tail -n 2
curl -sf "http://127.0.0.1:$PORT/metrics" | grep '^cgpip_jobs{state="done"} 1' > /dev/null ||
  fail "the server container's /metrics does not count the job as done"
echo "server container: dashboard and /metrics answer on 127.0.0.1:$PORT"
"${E[@]}" stop -t 20 cgpip-smoke-island > /dev/null
"${E[@]}" stop -t 20 cgpip-smoke-server > /dev/null
"${E[@]}" logs cgpip-smoke-island 2>&1 | grep "stopping after" > /dev/null || fail "the island container did not stop cleanly"
"${E[@]}" logs cgpip-smoke-server 2>&1 | grep "stopping; served" > /dev/null || fail "the server container did not stop cleanly"
"${E[@]}" run --rm -v cgpip-smoke-data:/data --entrypoint ls "$IMAGE" /data/jobs.db > /dev/null ||
  fail "no database on the volume"
echo "OK: job $job done by the island container on the server container; both stopped cleanly; jobs.db on the volume"
