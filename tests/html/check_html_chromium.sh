#!/bin/bash
# Render an ompl_grasp HTML plan report in headless Chromium and check that
#  (1) it runs without JavaScript errors: the page sets <body data-status="ok"> after its first frame
#      ("error: ..." from window.onerror), and the console log has no uncaught exception;
#  (2) the WebGL canvas is not blank: a screenshot of the page differs from a screenshot of a blank page of
#      the same size inside the canvas area, which shows many colours (and the page's own read-back agrees).
#
# usage: check_html_chromium.sh GENERATOR WORKDIR      (GENERATOR OUT.html writes the page)
#        check_html_chromium.sh --page PAGE.html WORKDIR
# Exit codes: 0 pass, 1 fail, 77 skipped (chromium or python3 missing; ctest SKIP_RETURN_CODE 77).
# Environment: CHROMIUM=/path/to/chromium overrides the browser.
set -u

if [ $# -ne 2 ] && [ $# -ne 3 ]; then
    echo "usage: $0 GENERATOR WORKDIR | --page PAGE.html WORKDIR" >&2
    exit 2
fi

chromium_bin="${CHROMIUM:-}"
if [ -z "$chromium_bin" ]; then
    for candidate in chromium chromium-browser google-chrome; do
        if command -v "$candidate" > /dev/null 2>&1; then
            chromium_bin=$(command -v "$candidate")
            break
        fi
    done
fi
if [ -z "$chromium_bin" ] || [ ! -x "$chromium_bin" ]; then
    echo "SKIP: chromium not found (install the Debian package 'chromium' or set CHROMIUM)"
    exit 77
fi
if ! command -v python3 > /dev/null 2>&1; then
    echo "SKIP: python3 not found (needed to compare the screenshots)"
    exit 77
fi

if [ "$1" = "--page" ]; then
    [ $# -eq 3 ] || { echo "usage: $0 --page PAGE.html WORKDIR" >&2; exit 2; }
    workdir=$3
    mkdir -p "$workdir" || exit 1
    page=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
else
    workdir=$2
    mkdir -p "$workdir" || exit 1
    workdir=$(cd "$workdir" && pwd)
    page=$workdir/report.html
    rm -f "$page"
    if ! "$1" "$page"; then
        echo "FAIL: the generator '$1' could not write $page"
        exit 1
    fi
fi
workdir=$(cd "$workdir" && pwd)
[ -s "$page" ] || { echo "FAIL: no page at $page"; exit 1; }

profile=$(mktemp -d "${TMPDIR:-/tmp}/ompl_grasp_chromium.XXXXXX")
cleanup() { rm -rf "$profile"; }
trap cleanup EXIT

width=1280
height=800
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --disable-extensions --mute-audio --hide-scrollbars
       --use-angle=swiftshader --enable-unsafe-swiftshader --force-device-scale-factor=1
       --window-size=$width,$height --virtual-time-budget=8000 --user-data-dir="$profile"
       --enable-logging=stderr --v=0)

run_chromium() {
    # run_chromium LOG ARGS...: chromium with the common flags, a time limit and its stderr in LOG
    local log=$1
    shift
    timeout 120 "$chromium_bin" "${flags[@]}" "$@" 2> "$log"
}

page_url="file://$page"
status=0

# (1) JavaScript errors
run_chromium "$workdir/dom.log" --dump-dom "$page_url" > "$workdir/dom.html"
rc=$?
if [ $rc -ne 0 ]; then
    echo "FAIL: chromium --dump-dom exited with $rc (log: $workdir/dom.log)"
    tail -n 20 "$workdir/dom.log"
    exit 1
fi
page_status=$(grep -o -m1 '<body[^>]*data-status="[^"]*"' "$workdir/dom.html" | sed 's/.*data-status="\([^"]*\)".*/\1/')
page_colours=$(grep -o -m1 'data-render="[0-9]*"' "$workdir/dom.html" | grep -o '[0-9]*')
echo "page status: '${page_status}', canvas colours read back by the page: '${page_colours}'"
if [ "$page_status" != "ok" ]; then
    echo "FAIL: the page did not finish its first frame without errors (data-status='${page_status}')"
    grep -i 'CONSOLE' "$workdir/dom.log" | head -n 20
    status=1
fi
if grep -E 'CONSOLE.*(Uncaught|TypeError|ReferenceError|SyntaxError)' "$workdir/dom.log" > "$workdir/js-errors.txt"; then
    echo "FAIL: JavaScript errors in the console:"
    head -n 20 "$workdir/js-errors.txt"
    status=1
fi
if [ -z "$page_colours" ] || [ "$page_colours" -lt 16 ]; then
    echo "FAIL: the page read back fewer than 16 distinct colours from its canvas ('${page_colours}')"
    status=1
fi

# (2) non-blank canvas: screenshot of the page vs a blank page of the same size
printf '<!DOCTYPE html><html><head><meta charset="utf-8"></head><body></body></html>\n' > "$workdir/blank.html"
rm -f "$workdir/page.png" "$workdir/blank.png"
run_chromium "$workdir/shot.log" --screenshot="$workdir/page.png" "$page_url" > /dev/null
run_chromium "$workdir/blank.log" --screenshot="$workdir/blank.png" "file://$workdir/blank.html" > /dev/null
if [ ! -s "$workdir/page.png" ] || [ ! -s "$workdir/blank.png" ]; then
    echo "FAIL: chromium wrote no screenshot (logs: $workdir/shot.log, $workdir/blank.log)"
    tail -n 20 "$workdir/shot.log"
    exit 1
fi

# The canvas is the page's #view element: x in [0, width - 340), y in [0, height - 44) (see HtmlReport.cpp).
python3 - "$workdir/page.png" "$workdir/blank.png" $((width - 340)) $((height - 44)) <<'PY' || status=1
import struct, sys, zlib

def decode_png(path):
    """Minimal PNG decoder (8-bit greyscale/RGB/RGBA, non-interlaced): (width, height, channels, rows)."""
    data = open(path, 'rb').read()
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        raise ValueError(path + ': not a PNG')
    pos, idat, header = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b'IHDR':
            header = struct.unpack('>IIBBBBB', body)
        elif kind == b'IDAT':
            idat.append(body)
        elif kind == b'IEND':
            break
    w, h, depth, colour, _, _, interlace = header
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(colour)
    if depth != 8 or channels is None or interlace != 0:
        raise ValueError('%s: unsupported PNG (depth %d, colour type %d, interlace %d)' % (path, depth, colour, interlace))
    raw = zlib.decompress(b''.join(idat))
    stride = w * channels
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(h):
        f = raw[i]
        line = bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        if f == 1:
            for x in range(channels, stride):
                line[x] = (line[x] + line[x - channels]) & 255
        elif f == 2:
            for x in range(stride):
                line[x] = (line[x] + prev[x]) & 255
        elif f == 3:
            for x in range(stride):
                left = line[x - channels] if x >= channels else 0
                line[x] = (line[x] + ((left + prev[x]) >> 1)) & 255
        elif f == 4:
            for x in range(stride):
                a = line[x - channels] if x >= channels else 0
                b = prev[x]
                c = prev[x - channels] if x >= channels else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if (pa <= pb and pa <= pc) else (b if pb <= pc else c)
                line[x] = (line[x] + pred) & 255
        elif f != 0:
            raise ValueError('%s: bad PNG filter %d' % (path, f))
        rows.append(line)
        prev = line
    return w, h, channels, rows

page_path, blank_path, cw, ch = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
pw, ph, pc, prow = decode_png(page_path)
bw, bh, bc, brow = decode_png(blank_path)
if (pw, ph) != (bw, bh):
    print('FAIL: screenshots differ in size: page %dx%d, blank %dx%d' % (pw, ph, bw, bh))
    sys.exit(1)
cw, ch = min(cw, pw), min(ch, ph)

def pixel(rows, channels, x, y):
    r = rows[y]
    k = x * channels
    return tuple(r[k:k + 3]) if channels >= 3 else (r[k],) * 3

# every 2nd pixel of the canvas area
colours, differ, background, total = set(), 0, {}, 0
for y in range(0, ch, 2):
    for x in range(0, cw, 2):
        p = pixel(prow, pc, x, y)
        total += 1
        colours.add(p)
        background[p] = background.get(p, 0) + 1
        if p != pixel(brow, bc, x, y):
            differ += 1
bg, bg_count = max(background.items(), key=lambda kv: kv[1])
non_background = 1.0 - bg_count / float(total)
print('canvas area %dx%d: %d distinct colours, %.1f%% of pixels differ from the blank page, '
      '%.1f%% differ from the dominant colour %s' % (cw, ch, len(colours), 100.0 * differ / total,
                                                     100.0 * non_background, bg))
ok = True
if len(colours) < 16:
    print('FAIL: the canvas shows fewer than 16 colours')
    ok = False
if differ < 0.5 * total:
    print('FAIL: the canvas area barely differs from a blank page (no WebGL clear colour?)')
    ok = False
if non_background < 0.08:
    print('FAIL: less than 8% of the canvas shows something other than the background (only the grid?)')
    ok = False
sys.exit(0 if ok else 1)
PY

if [ $status -eq 0 ]; then
    echo "PASS: $page renders without JavaScript errors and with a non-blank canvas (screenshot: $workdir/page.png)"
fi
exit $status
