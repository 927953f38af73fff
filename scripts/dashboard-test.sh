#!/usr/bin/env bash
# The dashboard in a real browser: a real server with a real island and two real jobs, Debian's chromium
# headless loading each page. The test checks the DOM the pages' scripts built (--dump-dom), that no script
# error happened (the pages count them in <body data-errors>), that a job name holding HTML stays text, and
# the JSON API, /metrics and the cancel token over curl. Screenshots go to OUT_DIR: jobs.png, job.png (curves
# and found/false alarm/missed overlays) and islands.png.
#
# Usage: scripts/dashboard-test.sh path/to/cgpip OUT_DIR
# Exits 0 on success, 1 on failure, 77 (skipped, saying why) without chromium or curl.
set -u -o pipefail
CGPIP=$(readlink -f "${1:?usage: $0 path/to/cgpip OUT_DIR}")
OUT=${2:?usage: $0 path/to/cgpip OUT_DIR}
DOMAIN=${CGPIP_DASHBOARD_DOMAIN:-59}
for tool in chromium curl; do
  command -v "$tool" > /dev/null || { echo "SKIP: no $tool (scripts/install-deps.sh installs it)"; exit 77; }
done
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
WORK=$(mktemp -d "${TMPDIR:-/tmp}/cgpip-dashboard.XXXXXX")
PIDS=()
cleanup() {
  local rc=$?
  for pid in "${PIDS[@]}"; do kill -TERM "$pid" 2> /dev/null; done
  for pid in "${PIDS[@]}"; do wait "$pid" 2> /dev/null; done
  if [[ $rc != 0 && $rc != 77 ]]; then
    for f in "$WORK"/*.log; do [[ -f $f ]] && { echo "----- $(basename "$f") -----"; tail -n 30 "$f"; }; done >&2
  fi
  rm -rf "$WORK"
  exit "$rc"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cg() { "$CGPIP" "$@" --domain "$DOMAIN" --loopback; }

# Chromium as the machine's closed network needs it: no background connections, a fresh profile.
browser() {
  chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$WORK/profile" --virtual-time-budget=8000 "$@" \
    2>> "$WORK/chromium.log"
}
dom() { browser --dump-dom "$URL$1" > "$WORK/dom.html" || fail "chromium could not load $1"; }
has() { grep -Eq "$1" "$WORK/dom.html" || { cp "$WORK/dom.html" "$OUT/failed-$PAGE.html"; fail "$2 (page $PAGE: its DOM is in $OUT/failed-$PAGE.html)"; }; }

"$CGPIP" demo-scenes --out "$WORK/scenes" --train 6 --validation 4 > /dev/null || fail "cgpip demo-scenes"
echo "s3cret-$RANDOM$RANDOM" > "$WORK/token"
# Started directly, not through cg, so that $! is cgpip's own pid.
"$CGPIP" server --db "$WORK/jobs.db" --http 127.0.0.1:0 --http-token-file "$WORK/token" --domain "$DOMAIN" --loopback \
  > "$WORK/server.log" 2>&1 &
PIDS+=($!)
"$CGPIP" island --threads 2 --cache-mb 64 --domain "$DOMAIN" --loopback > "$WORK/island.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do grep -q "dashboard on" "$WORK/server.log" && break; sleep 0.1; done
URL=$(grep -o 'dashboard on http://[0-9.:]*' "$WORK/server.log" | awk '{print $3}')
[[ -n $URL ]] || fail "the server never said where its dashboard is"
echo "dashboard: $URL"

NAME='cup <img src=x onerror=window.cgpipPwned=1>'
job_a=$(cg submit "$WORK/scenes" --name "$NAME" --max-evals 8000 --graph-length 30 --resize 160x120 --timeout 30 \
  2> "$WORK/submit.log") || fail "cgpip submit"
cg wait "$job_a" > /dev/null 2>&1 || fail "cgpip wait $job_a"
job_b=$(cg submit "$WORK/scenes" --name long --max-evals 100000000 --graph-length 30 --resize 160x120 --timeout 30 \
  2>> "$WORK/submit.log") || fail "cgpip submit"
for _ in $(seq 100); do
  curl -sf "$URL/api/jobs/$job_b" | grep '"islands":\["' > /dev/null && break
  sleep 0.2
done
echo "jobs: $job_a done, $job_b running"

# The JSON API and the metrics.
curl -sf "$URL/api/status" > "$WORK/status.json" || fail "GET /api/status"
grep -q '"version":1' "$WORK/status.json" || fail "/api/status has no version 1: $(head -c 300 "$WORK/status.json")"
for id in "$job_a" "$job_b"; do grep -q "\"id\":$id," "$WORK/status.json" || fail "/api/status has no job $id"; done
curl -sf "$URL/metrics" > "$WORK/metrics.txt" || fail "GET /metrics"
for family in 'cgpip_jobs\{state="done"\} 1' 'cgpip_jobs\{state="running"\} 1' "cgpip_job_evaluations_total\{job=\"$job_a\"" \
  'cgpip_syncs_total [1-9]' 'cgpip_live_islands 2' 'cgpip_rejected_claims_total 0' \
  'cgpip_job_verification_seconds_total' 'cgpip_store_write_seconds_total 0\.[0-9]'; do
  grep -Eq "^$family" "$WORK/metrics.txt" || fail "/metrics has no line like '$family'"
done
grep -q 'name="cup <img src=x onerror=window.cgpipPwned=1>"' "$WORK/metrics.txt" || fail "/metrics mislabels job $job_a"
echo "metrics: $(grep -c '^# TYPE' "$WORK/metrics.txt") families; $(grep '^cgpip_syncs_total' "$WORK/metrics.txt")"
code() { curl -s -o /dev/null -w '%{http_code}' "$@"; }
[[ $(code "$URL/api/jobs/$job_a/files/..%2F..%2Fjobs.db") == 404 ]] || fail "a path out of the job's folder was served"
[[ $(code "$URL/api/jobs/999") == 404 ]] || fail "GET /api/jobs/999 is not 404"
[[ $(code -X POST -d "" "$URL/api/jobs/$job_b/cancel") == 403 ]] || fail "cancel without a token was not refused"
[[ $(code -X POST -d "" -H "Authorization: Bearer wrong" "$URL/api/jobs/$job_b/cancel") == 403 ]] ||
  fail "cancel with a wrong token was not refused"

PAGE=jobs
dom /
has '<body[^>]*data-errors="0"' "a script error on the jobs page: $(grep -o '<pre id="errors"[^<]*' "$WORK/dom.html")"
has '<body[^>]*data-ready="1"' "the jobs page never rendered"
has "<tr data-job=\"$job_a\">.*<td class=\"state-done\">done</td>" "job $job_a is not listed as done"
has "<tr data-job=\"$job_b\">.*<td class=\"state-running\">running</td>" "job $job_b is not listed as running"
has '&lt;img src=x onerror=window.cgpipPwned=1&gt;' "the job's name is not shown as text"
grep -q '<img src="x"' "$WORK/dom.html" && fail "the job's name became HTML on the jobs page"
browser --window-size=1280,600 --screenshot="$OUT/jobs.png" "$URL/" > /dev/null || fail "screenshot of /"

PAGE=job
dom "/job/$job_a"
has '<body[^>]*data-errors="0"' "a script error on the job page: $(grep -o '<pre id="errors"[^<]*' "$WORK/dom.html")"
has '<body[^>]*data-ready="1"' "the job page never rendered"
has "<img id=\"curve-evaluations\"[^>]*src=\"/api/jobs/$job_a/curve.svg" "no curve over evaluations"
has "<img id=\"curve-seconds\"[^>]*src=\"/api/jobs/$job_a/curve.svg\?axis=seconds" "no curve over time"
[[ $(grep -o "src=\"/api/jobs/$job_a/overlays/[^\"]*\"" "$WORK/dom.html" | wc -l) == 4 ]] ||
  fail "the job page does not show the 4 validation overlays"
has 'class="swatch found"' "no legend of the overlay colours"
has "<img src=\"/api/jobs/$job_a/graph.svg" "no graph"
has '<pre id="code">// [A-Za-z0-9]*Filter: an object detector' "no C++ listing"
has 'cv::Mat [A-Za-z0-9]*Filter::apply\(' "the C++ listing has no apply()"
has "href=\"/api/jobs/$job_a/files/best.json\"" "no best.json download"
grep -q '<img src="x"' "$WORK/dom.html" && fail "the job's name became HTML on the job page"
curl -sf "$URL/api/jobs/$job_a/files/best.json" | grep '"format": "cgpip-genome"' > /dev/null || fail "the best.json download is not a detector"
has "href=\"/api/jobs/$job_a/files/export.tar.gz\"" "no download of the export as an archive"
curl -sf -o "$WORK/export.tar.gz" "$URL/api/jobs/$job_a/files/export.tar.gz" || fail "GET export.tar.gz"
# The listing first: grep -q ends early, and under pipefail tar's SIGPIPE would fail the check.
listing=$(tar -tzf "$WORK/export.tar.gz") || fail "export.tar.gz is not a .tar.gz"
grep -q "^job-$job_a-export/[A-Za-z0-9]*Filter.cpp$" <<< "$listing" ||
  fail "export.tar.gz holds no filter: $(head -n 5 <<< "$listing")"
curl -sf "$URL/api/jobs/$job_a/curve.svg" | grep '<polyline class="fitness"' > /dev/null || fail "the curve has no fitness line"
browser --window-size=1280,1500 --screenshot="$OUT/job.png" "$URL/job/$job_a" > /dev/null || fail "screenshot of the job"

PAGE=islands
dom /islands
has '<body[^>]*data-errors="0"' "a script error on the islands page"
[[ $(grep -o "<tr data-island=" "$WORK/dom.html" | wc -l) == 2 ]] || fail "the islands page does not list 2 islands"
has "<a href=\"/job/$job_b\">$job_b</a>" "the islands are not shown on job $job_b"
[[ $(grep -oE '<td class="speed">[0-9]+\.[0-9]{2}</td>' "$WORK/dom.html" | wc -l) == 2 ]] ||
  fail "the islands page does not show both islands' measured speed"
browser --window-size=1280,400 --screenshot="$OUT/islands.png" "$URL/islands" > /dev/null || fail "screenshot of /islands"

# The error count is live: a page whose API call fails says so.
PAGE=missing
dom /job/999
has '<body[^>]*data-errors="[1-9]' "a failing API call was not counted as an error"

[[ $(code -X POST -d "" -H "Authorization: Bearer $(cat "$WORK/token")" "$URL/api/jobs/$job_b/cancel") == 200 ]] ||
  fail "cancel with the token failed"
cg wait "$job_b" > /dev/null 2>&1
[[ $? == 3 ]] || fail "job $job_b did not end cancelled"
echo "browser: jobs, job and islands pages built with no script error; the name stayed text; cancel needs the token"
echo "OK: screenshots in $OUT: jobs.png job.png islands.png"
