#!/usr/bin/env bash
# The pages users read inside their tools, checked in a real browser: each FMU's
# documentation/index.html (unpacked from target/fmu/*.fmu, with its model.png), the
# main job's report.html and the linearisation page (scripts/linearize.sh, written here
# for the paper's load cases), loaded headless from the file system in Debian's Chromium by
# Playwright (playwright-core from npm, pinned in scripts/check-docs/package-lock.json;
# it drives /usr/bin/chromium and downloads no browser). Per page: no console error, no
# request outside the page's own files, every image decoded, the equations (MathML)
# and drawings (SVG) rendered, its sections present, and a screenshot under
# target/docs-check/ (scripts/check-docs/check.mjs). Then three negative controls must
# fail, each with its reason: a report whose figure is missing, a page that loads an
# external image, an empty page. Installs chromium, nodejs and npm from Debian if missing.
# Usage: scripts/check-docs.sh [the main job's out dir, default out]
set -euo pipefail
cd "$(dirname "$0")/.."
report_dir=${1:-out}
out=target/docs-check

source scripts/lib.sh
need chromium:chromium nodejs:node npm:npm
for f in target/fmu/fmu_plant.fmu target/fmu/fmu_controller.fmu; do
  [ -f "$f" ] || { echo "$f is missing: run scripts/package.sh" >&2; exit 1; }
done
[ -f "$report_dir/report.html" ] || {
  echo "$report_dir/report.html is missing: run scripts/run-cases.sh $report_dir" >&2; exit 1; }
(cd scripts/check-docs && npm ci --no-audit --no-fund --loglevel=error >/dev/null)

rm -rf "$out"
mkdir -p "$out"
for id in fmu_plant fmu_controller; do
  python3 -m zipfile -e "target/fmu/$id.fmu" "$out/$id"
done
scripts/linearize.sh "$out/linearize" >/dev/null
fmu_page='"images": 1, "math": 8, "svg": 2, "text": 6000,
  "ids": ["model", "equations", "loop", "variables", "sets", "reproduction", "about"]'
report_page='"images": 4, "math": 2, "svg": 0, "text": 1500, "ids": ["table", "figures", "provenance"]'
cat > "$out/pages.json" <<JSON
[{"name": "fmu_plant", "path": "$out/fmu_plant/documentation/index.html", $fmu_page},
 {"name": "fmu_controller", "path": "$out/fmu_controller/documentation/index.html", $fmu_page},
 {"name": "report", "path": "$report_dir/report.html", $report_page},
 {"name": "linearize", "path": "$out/linearize/index.html", "images": 3, "math": 2, "svg": 0,
  "text": 2000, "ids": ["point", "nominal", "light-short", "heavy-long"]}]
JSON
node scripts/check-docs/check.mjs "$out" "$out/pages.json"

echo "negative controls (each must fail, with its reason):"
mkdir -p "$out/controls/missing-figure" "$out/controls/external" "$out/controls/empty"
python3 - "$report_dir/report.html" "$out/fmu_plant/documentation/index.html" "$out/controls" <<'PY'
import re, sys
report, page, controls = (open(sys.argv[1]).read(), open(sys.argv[2]).read(), sys.argv[3])
broken = re.sub(r'src="data:image/png;base64,[^"]*"', 'src="nominal.png"', report, count=1)
open(f"{controls}/missing-figure/report.html", "w").write(broken)
external = page.replace("</body>", '<img src="https://example.invalid/logo.png" alt="x"></body>')
open(f"{controls}/external/index.html", "w").write(external)
open(f"{controls}/empty/index.html", "w").write("<!DOCTYPE html><html><body></body></html>")
PY
cat > "$out/controls.json" <<JSON
[{"name": "control-missing-figure", "path": "$out/controls/missing-figure/report.html", $report_page},
 {"name": "control-external", "path": "$out/controls/external/index.html", $fmu_page},
 {"name": "control-empty", "path": "$out/controls/empty/index.html", $fmu_page}]
JSON
if controls=$(node scripts/check-docs/check.mjs "$out/controls" "$out/controls.json"); then
  echo "$controls"
  echo "a broken page passed the check" >&2
  exit 1
fi
sed 's/^/  /' <<<"$controls"
for reason in "image not decoded" "request outside the page's files: https://example.invalid" \
  "no section #model" "docs check: 0 pages passed, 3 failed"; do
  grep -qF "$reason" <<<"$controls" || { echo "a negative control failed without: $reason" >&2; exit 1; }
done
echo "docs check: the pages pass, the three broken ones fail for their reasons"
