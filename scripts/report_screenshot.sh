#!/usr/bin/env bash
# The picture of the report's first screen in the README: headless Chromium
# screenshots a real report (default: the main job's, output/default) at a
# laptop's window size into docs/report-first-screen.png.
# Usage: scripts/report_screenshot.sh [REPORT.html] [OUT.png]
set -euo pipefail
cd "$(dirname "$0")/.."
page=${1:-output/default/report.html}
out=${2:-docs/report-first-screen.png}
if [ ! -f "$page" ]; then
  echo "report_screenshot: no $page; run scripts/main.sh first" >&2
  exit 2
fi
chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1280,900 \
  --screenshot="$(realpath -m "$out")" "file://$(realpath "$page")" 2>/dev/null
echo "report_screenshot: wrote $out from $page"
