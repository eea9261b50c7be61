# Headless Chromium for isc-view's browser tests: Debian's /usr/bin/chromium, as root with no
# sandbox, a fresh profile, no network of its own; WebGL through SwiftShader (no GPU here).
# find_chromium first: it exits 77 (skipped) when chromium is absent.
find_chromium() {
  chromium_bin="${ISC_CHROMIUM:-/usr/bin/chromium}"
  if [[ ! -x $chromium_bin ]]; then
    echo "SKIP: chromium not installed ($chromium_bin); tools/bootstrap installs it"
    exit 77
  fi
}
# open_page URL REPORT [SCREENSHOT]: the page in Chromium, driven over the DevTools protocol in
# real time until its test is done (cdp_page.mjs, over --remote-debugging-pipe: any Node >= 18);
# its report JSON into REPORT.
open_page() {
  "${ISC_NODE:-node}" "$(dirname "${BASH_SOURCE[0]}")/cdp_page.mjs" "$chromium_bin" "$@"
}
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
