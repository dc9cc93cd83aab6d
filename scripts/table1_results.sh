#!/usr/bin/env bash
# Regenerates results/table1/ (or --out RESULTS_DIR) from a finished Table I campaign file:
#   scripts/table1_results.sh DIR/campaign.h5 [--command "the command that produced it"] [--out RESULTS_DIR]
# Writes table.md, table.csv and table.json (conisim table), the three plots
# (scripts/plot_campaign.py) and provenance.md: the command, commit, host, CPU, start, end and
# wall time, all read from the campaign file's header. It refuses an incomplete campaign. Rerun
# it after any change that alters the numbers.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
conisim="${CONISIM_BIN:-$root/build/conisim}"
h5="${1:?usage: scripts/table1_results.sh DIR/campaign.h5 [--command TEXT] [--out RESULTS_DIR]}"
shift
command="conisim campaign scenarios/table1.yaml --out DIR -j 2"
out="$root/results/table1"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --command) command="${2:?--command needs its text}"; shift 2 ;;
    --out) out="${2:?--out needs a directory}"; shift 2 ;;
    *) echo "table1_results: unknown argument $1" >&2; exit 2 ;;
  esac
done
py=/usr/bin/python3
"$py" -c "import h5py, matplotlib, numpy" || { echo "table1_results: needs Debian's python3-h5py, -matplotlib, -numpy" >&2; exit 2; }
complete="$("$py" -c "import h5py,sys; print(int(h5py.File(sys.argv[1],'r').attrs['complete']))" "$h5")"
if [[ "$complete" != 1 ]]; then
  echo "table1_results: $h5 is not complete (resume the campaign first)" >&2
  exit 2
fi
mkdir -p "$out"
"$conisim" table "$h5" --format md > "$out/table.md.tmp" && mv "$out/table.md.tmp" "$out/table.md"
"$conisim" table "$h5" --format csv > "$out/table.csv.tmp" && mv "$out/table.csv.tmp" "$out/table.csv"
"$conisim" table "$h5" --format json > "$out/table.json.tmp" && mv "$out/table.json.tmp" "$out/table.json"
"$py" "$root/scripts/plot_campaign.py" "$h5" --out "$out" --conisim "$conisim" > /dev/null
name="$(realpath -m --relative-to="$root/results" "$out")"  # results/NAME; outside results/, its basename
[[ "$name" == ..* ]] && name="$(basename "$out")"
"$py" - "$h5" "$command" "$name" > "$out/provenance.md.tmp" <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1], "r")
a = f.attrs
def s(k):
    v = a.get(k, "")
    return v.decode() if isinstance(v, bytes) else v
n = f["trials/index"].shape[0]
wall = float(a["wall_time_s"])
print("# Provenance of results/%s/\n" % sys.argv[3])
print("| | |\n| --- | --- |")
print("| command | `%s` |" % sys.argv[2])
print("| tables and plots | `scripts/table1_results.sh DIR/campaign.h5%s` |" % ("" if sys.argv[3] == "table1" else " --out results/" + sys.argv[3]))
print("| conisim | %s, commit `%s` |" % (s("conisim_version"), s("git_commit")))
print("| campaign seed | %s |" % s("campaign_seed"))
print("| trials | %d (%d per cell) |" % (n, int(a["trials_per_cell"])))
print("| host, CPU | %s, %s |" % (s("host"), s("cpu")))
print("| worker processes | %d |" % int(a["jobs"]))
print("| start, end (UTC) | %s, %s |" % (s("start_time_utc"), s("end_time_utc")))
# The header holds the invocation that finished the file; a resumed campaign ran earlier ones too.
print("| wall time of that invocation | %.0f s (%.2f h) |" % (wall, wall / 3600.0))
PY
mv "$out/provenance.md.tmp" "$out/provenance.md"
echo "$out: table.md table.csv table.json success_rates.png clearance.png compute_times.png provenance.md"
