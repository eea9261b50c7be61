# Headless Chromium for isc-view's browser tests: Debian's /usr/bin/chromium, as root with no
# sandbox, a fresh profile, no network of its own; WebGL through SwiftShader (no GPU here).
#   run_chromium ARGS... URL      (find_chromium first: exits 77, skipped, when it is absent)
find_chromium() {
  chromium_bin="${ISC_CHROMIUM:-/usr/bin/chromium}"
  if [[ ! -x $chromium_bin ]]; then
    echo "SKIP: chromium not installed ($chromium_bin); tools/bootstrap installs it"
    exit 77
  fi
}
run_chromium() {
  local profile
  profile="$(mktemp -d)"
  timeout 90 "$chromium_bin" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync --user-data-dir="$profile" \
    --use-angle=swiftshader --enable-unsafe-swiftshader --window-size=1600,1000 --hide-scrollbars "$@" 2>"$profile.log"
  local rc=$?
  rm -rf "$profile" "$profile.log"
  return $rc
}
# The page's test report (the <pre id="isc-test-report"> it fills) from a DOM dump on stdin.
test_report() { python3 -c '
import html, re, sys
m = re.search(r"<pre id=\"isc-test-report\"[^>]*>(.*?)</pre>", sys.stdin.read(), re.S)
print(html.unescape(m.group(1)) if m else "")'; }
# A screenshot that shows something: many colours, and the 3D view (left half) not one flat colour.
check_screenshot() {
  "$python_pil" - "$1" <<'PY'
import sys
from PIL import Image, ImageStat
img = Image.open(sys.argv[1]).convert("RGB")
w, h = img.size
colours = len(img.getcolors(maxcolors=1 << 20) or [])
view = img.crop((0, 40, w // 2, h * 3 // 5))
spread = max(ImageStat.Stat(view).stddev)
assert colours > 500, f"{sys.argv[1]}: only {colours} colours: blank?"
assert spread > 10, f"{sys.argv[1]}: the 3D view is flat (stddev {spread:.1f}): nothing drawn?"
print(f"screenshot {sys.argv[1]}: {w}x{h}, {colours} colours, 3D view stddev {spread:.0f}")
PY
}
