# Sourced by the benches that measure a running `tpps serve` (bench/load.sh,
# bench/mixed_scene.sh served). start_serve TPPS WORK [ARGS...] runs `TPPS serve` on a free
# loopback port with ARGS, waits until /healthz answers (its body in WORK/health.json), and
# sets `port`; the server is sent SIGTERM and waited for when the calling script exits (after
# which WORK is removed). Exits 1 with the server's log when it does not come up.
command -v curl > /dev/null || { echo "$0: curl not found" >&2; exit 1; }
export no_proxy='*' NO_PROXY='*'  # loopback only, never through a proxy
serve_pid=""
serve_work=""
stop_serve() {
  [ -n "$serve_pid" ] && kill -TERM "$serve_pid" 2> /dev/null && wait "$serve_pid" 2> /dev/null || true
  [ -n "$serve_work" ] && rm -rf "$serve_work"
}
start_serve() {
  local tpps=$1
  serve_work=$2
  shift 2
  trap stop_serve EXIT
  "$tpps" serve --host 127.0.0.1 --port 0 "$@" > "$serve_work/serve.out" 2> "$serve_work/serve.log" &
  serve_pid=$!
  for _ in $(seq 1 300); do
    port=$(sed -n 's|.*http://127\.0\.0\.1:\([0-9]*\)/.*|\1|p' "$serve_work/serve.out")
    [ -n "$port" ] && curl -sf "http://127.0.0.1:$port/healthz" > "$serve_work/health.json" 2> /dev/null && return 0
    sleep 0.1
  done
  echo "$0: tpps serve did not come up" >&2
  cat "$serve_work/serve.log" >&2
  exit 1
}
