# Shared by isc-view's tests: start isc-view on a free port and wait for its address line.
#   start_view OUTFILE ARGS...   sets view_pid and view_url
start_view() {
  local out="$1"
  shift
  "$view" "$@" --port 0 >"$out" 2>&1 &
  view_pid=$!
  for _ in $(seq 200); do
    view_url=$(grep -o 'http://127.0.0.1:[0-9]*' "$out" || true)
    [[ -n $view_url ]] && return 0
    kill -0 "$view_pid" 2>/dev/null || { cat "$out"; fail "isc-view exited at start-up"; }
    sleep 0.02
  done
  cat "$out"
  fail "isc-view printed no address"
}
stop_view() {
  kill -TERM "$view_pid" 2>/dev/null || true
  local rc=0
  wait "$view_pid" || rc=$?
  view_pid=""
  return $rc
}
