#!/usr/bin/env bash
# The page `koebe batch` writes, opened in headless Chromium (Debian's, installed if missing): it
# renders without console errors or refused loads, its table has one row per job, nothing a file
# name holds is run as script, and a screenshot is written (kept at $KOEBE_SCREENSHOT if set).
# The table sorts by a clicked column and every thumbnail loads and links its picture. Then the
# page `koebe demo` writes: one row per map. First a probe page with a deliberate console
# error checks that errors are seen at all.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

fail() {
    echo "browser test FAILED: $*" >&2
    exit 1
}

if ! command -v chromium >/dev/null; then
    echo "== installing chromium"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq || fail "apt-get update failed"
    apt-get install -y -qq chromium >/dev/null || fail "cannot install chromium"
fi

cargo build --quiet -p koebe-cli --bin koebe
koebe="$root/target/debug/koebe"
work=$(mktemp -d /tmp/koebe-browser.XXXXXX)
trap 'rm -rf "$work"' EXIT

# Runs headless Chromium on a page with `$@` and its console output in $work/console.log.
browse() {
    local page=$1
    shift
    chromium --headless --no-sandbox --disable-gpu --disable-quic --disable-background-networking \
        --disable-component-update --disable-sync --no-first-run --hide-scrollbars \
        --user-data-dir="$(mktemp -d "$work/profile.XXXXXX")" --enable-logging=stderr --v=0 \
        "$@" "file://$page" 2>"$work/console.log"
}

# Console messages and refused loads in what Chromium logged.
console_errors() {
    grep -E 'CONSOLE|Refused to|Failed to load|ERR_FILE_NOT_FOUND' "$work/console.log" || true
}

echo "== probe: a console error is seen"
printf '<!DOCTYPE html><title>probe</title><script>console.error("probe error")</script>\n' >"$work/probe.html"
browse "$work/probe.html" --dump-dom >/dev/null
console_errors | grep -q "probe error" || fail "a console error on a probe page was not seen; the check below would be blind"

echo "== a batch with good and bad jobs"
bad_name="$work/<script>alert(1)<\\script>.obj"
printf 'v 0 0 0\nf 1 2\n' >"$bad_name"
manifest="$work/jobs.jsonl"
{
    for mesh in gc_cat_head.obj gc_lego.ply bff_hemisphere.obj; do
        stem=${mesh%%.*}
        printf '{"command": "disk", "input": "%s", "outputs": {"map": "%s.obj", "png": "%s.png", "render": "%s.render.png", "report": "%s.json"}}\n' \
            "$root/data/meshes/$mesh" "$stem" "$stem" "$stem" "$stem"
    done
    printf '{"command": "sphere", "input": "%s", "outputs": {"map": "bunny.obj", "png": "bunny.png", "report": "bunny.json"}}\n' \
        "$root/data/meshes/potpourri3d_bunny_small.ply"
    printf '{"command": "disk", "input": "%s", "outputs": {"map": "missing.obj"}}\n' "$work/missing.obj"
    printf '{"command": "disk", "input": "%s", "outputs": {"map": "torus.obj"}}\n' "$root/data/meshes/odedstein_torus.obj"
    python3 -c 'import json,sys; print(json.dumps({"command": "disk", "input": sys.argv[1], "outputs": {"map": "evil.obj"}}))' "$bad_name"
} >"$manifest"
jobs=$(wc -l <"$manifest")
status=0
"$koebe" batch "$manifest" --jobs 2 --out "$work/out" || status=$?
[ "$status" = 3 ] || fail "expected exit status 3 (three bad jobs), got $status"
page="$work/out/index.html"

echo "== the page in Chromium"
browse "$page" --dump-dom >"$work/dom.html"
errors=$(console_errors)
[ -z "$errors" ] || fail "console errors or refused loads on the page: $errors"
rows=$(python3 - "$work/dom.html" <<'PY'
import html.parser, sys

class Rows(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.body = False
        self.rows = 0
        self.scripts = 0
        self.images = []

    def handle_starttag(self, tag, attrs):
        if tag == "tbody":
            self.body = True
        elif tag == "tr" and self.body:
            self.rows += 1
        elif tag == "script":
            self.scripts += 1
        elif tag == "img":
            self.images.append(dict(attrs)["src"])

    def handle_endtag(self, tag):
        if tag == "tbody":
            self.body = False

parser = Rows()
parser.feed(open(sys.argv[1]).read())
assert parser.scripts == 1, f"{parser.scripts} script elements (only the table sorter belongs there)"
assert parser.images, "no thumbnails"
assert all(not src.startswith(("http:", "https:", "//", "/")) for src in parser.images), parser.images
print(parser.rows)
PY
) || fail "the page's DOM is not as expected"
[ "$rows" = "$jobs" ] || fail "the table has $rows rows for $jobs jobs"
grep -q '&lt;script&gt;alert(1)' "$work/dom.html" || fail "the file name with <script> is not shown as text"
shot="${KOEBE_SCREENSHOT:-$work/screenshot.png}"
browse "$page" --screenshot="$shot" --window-size=1280,1400 >/dev/null
[ -s "$shot" ] || fail "no screenshot written"
echo "page rendered: $rows rows for $jobs jobs, no console errors; screenshot $shot"

echo "== sorting the table and loading the thumbnails in Chromium"
# The same page with a probe script after it: clicks the seconds heading twice (ascending, then
# descending) and records the column's order and the thumbnails that did not load.
probe="$work/out/probe.html"
{
    cat "$page"
    cat <<'JS'
<script>
var heads = Array.prototype.slice.call(document.querySelectorAll('#jobs th'));
var col = heads.findIndex(function (h) { return h.textContent.trim() === 'seconds'; });
function order() {
    return Array.prototype.map.call(document.querySelectorAll('#jobs tbody tr'),
        function (r) { return r.cells[col].dataset.v; }).join(',');
}
heads[col].click();
document.body.dataset.ascending = order();
heads[col].click();
document.body.dataset.descending = order();
window.addEventListener('load', function () {
    var images = Array.prototype.slice.call(document.querySelectorAll('#jobs img'));
    document.body.dataset.images = images.length;
    document.body.dataset.broken = images.filter(function (i) { return !(i.naturalWidth > 0); }).length;
    document.body.dataset.unlinked = images.filter(function (i) {
        return !(i.parentElement.tagName === 'A' && i.parentElement.getAttribute('href') === i.getAttribute('src'));
    }).length;
});
</script>
JS
} >"$probe"
browse "$probe" --dump-dom --virtual-time-budget=10000 --window-size=1280,4000 >"$work/probe-dom.html"
errors=$(console_errors)
[ -z "$errors" ] || fail "console errors while sorting: $errors"
python3 - "$work/probe-dom.html" "$jobs" <<'PY' || fail "sorting or thumbnails are not as expected"
import re, sys
text = open(sys.argv[1]).read()
body = re.search(r"<body([^>]*)>", text).group(1)
data = dict(re.findall(r'data-([a-z]+)="([^"]*)"', body))
asc = [float(v) for v in data["ascending"].split(",")]
desc = [float(v) for v in data["descending"].split(",")]
assert len(asc) == int(sys.argv[2]), f"{len(asc)} rows sorted"
assert asc == sorted(asc), f"ascending: {asc}"
assert desc == sorted(asc, reverse=True), f"descending: {desc}"
assert int(data["images"]) > 0, "no thumbnails"
assert data["broken"] == "0", f"{data['broken']} of {data['images']} thumbnails did not load"
assert data["unlinked"] == "0", f"{data['unlinked']} thumbnails do not link to their picture"
print(f"sorted {len(asc)} rows both ways; {data['images']} thumbnails loaded, each linking its picture")
PY

echo "== the demo's page in Chromium"
"$koebe" demo --out "$work/demo" >/dev/null 2>"$work/demo.log" || { tail -n 5 "$work/demo.log" >&2; fail "koebe demo failed"; }
reports=$(find "$work/demo" -mindepth 2 -name '*.json' | wc -l)
browse "$work/demo/index.html" --dump-dom >"$work/demo-dom.html"
errors=$(console_errors)
[ -z "$errors" ] || fail "console errors or refused loads on the demo's page: $errors"
demo_rows=$(python3 - "$work/demo-dom.html" <<'PY'
import re, sys
body = open(sys.argv[1]).read().split("<tbody>", 1)[1].split("</tbody>", 1)[0]
print(len(re.findall(r"<tr[ >]", body)))
PY
)
[ "$reports" -gt 0 ] && [ "$demo_rows" = "$reports" ] || fail "the demo's page has $demo_rows rows for $reports reports"
echo "demo page rendered: $demo_rows rows, one per map"
echo "browser test passed"
