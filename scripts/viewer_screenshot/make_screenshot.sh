#!/usr/bin/env bash
# A screenshot of an MCAP export in rerun's web viewer (npm @rerun-io/web-viewer), rendered by
# Debian's chromium (software rasteriser, headless) through playwright-core. Not part of the tests:
# it made docs/images/rerun_default_mcap.png (docs/visualisation.md).
#   make_screenshot.sh TRIAL.mcap OUT.png [TIME_S]
# Needs node, npm, chromium (apt-get install chromium), network access to the npm registry.
set -euo pipefail
mcap=$(realpath "$1") out=$(realpath -m "$2") t=${3:-18}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
server=""
cleanup() { [[ -n "$server" ]] && kill "$server" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
cd "$work"
npm install --no-audit --no-fund --loglevel=error @rerun-io/web-viewer@0.33.0 playwright-core@1.66.1 >&2
mkdir site && cp -r node_modules/@rerun-io/web-viewer site/rr && cp "$here/index.html" site/ && ln -s "$mcap" site/default.mcap
port=$(/usr/bin/python3 -c "import socket; s = socket.socket(); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])")
/usr/bin/python3 -m http.server "$port" --bind 127.0.0.1 --directory site > http.log 2>&1 &
server=$!
sleep 1
cp "$here/shot.mjs" .
node shot.mjs "$t" "$out" "http://127.0.0.1:$port/index.html"
echo "wrote $out"
