#!/usr/bin/env bash
# Results of a new planner flown alone on an earlier campaign's seeds (docs/campaign.md, "Joining
# along a paired axis"), beside every planner of that campaign:
#   scripts/joined_results.sh NEW.h5 --with EARLIER.h5 --out RESULTS_DIR --command TEXT [--collision sphere --margin M]
# RESULTS_DIR gets campaign.h5 (a copy of NEW.h5), table.md/.csv/.json and provenance.md for the new
# run alone (scripts/table1_results.sh); five_planners.md/.json, every planner of the joined file
# (`conisim merge --join planner`); paired.md/.json, each planner against the new one, trial by
# trial (`conisim table --paired-axis planner --reference NEW`); the plots of the joined file. With
# --collision/--margin, also the *_rescored.md/.json versions of the last two under that rule.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
conisim="${CONISIM_BIN:-$root/build/conisim}"
new="${1:?usage: scripts/joined_results.sh NEW.h5 --with EARLIER.h5 --out DIR --command TEXT [--collision C --margin M]}"
shift
with="" out="" command="" rescore=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --with) with="${2:?--with needs a file}"; shift 2 ;;
    --out) out="${2:?--out needs a directory}"; shift 2 ;;
    --command) command="${2:?--command needs its text}"; shift 2 ;;
    --collision|--margin) rescore+=("$1" "${2:?$1 needs a value}"); shift 2 ;;
    *) echo "joined_results: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ -n "$with" && -n "$out" && -n "$command" ]] || { echo "joined_results: --with, --out and --command are required" >&2; exit 2; }
py=/usr/bin/python3
mkdir -p "$out"
[[ "$(realpath "$new")" == "$(realpath -m "$out/campaign.h5")" ]] || cp "$new" "$out/campaign.h5"
CONISIM_BIN="$conisim" "$root/scripts/table1_results.sh" "$out/campaign.h5" --out "$out" --command "$command" > /dev/null
# The tables here come from this script, not from table1_results.sh alone.
sed -i "s#^| tables and plots | .*#| tables and plots | \`scripts/joined_results.sh DIR/campaign.h5 --with $with --out $out${rescore:+ ${rescore[*]}} --command ...\` |#" "$out/provenance.md"
reference="$("$py" -c "import h5py,sys; a=h5py.File(sys.argv[1],'r')['header/axes/planner'][()]; assert len(a)==1, 'NEW.h5 must hold one planner'; print(a[0].decode() if isinstance(a[0],bytes) else a[0])" "$out/campaign.h5")"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$conisim" merge "$with" "$out/campaign.h5" --join planner --out "$tmp/joined.h5" > /dev/null
tables() {  # $1: suffix, then the scoring arguments
  local suffix="$1"; shift
  for fmt in md json; do
    "$conisim" table "$tmp/joined.h5" "$@" --format "$fmt" > "$out/five_planners$suffix.$fmt"
    "$conisim" table "$tmp/joined.h5" "$@" --paired-axis planner --reference "$reference" --format "$fmt" > "$out/paired$suffix.$fmt"
  done
}
tables ""
if [[ ${#rescore[@]} -gt 0 ]]; then tables "_rescored" "${rescore[@]}"; fi
sed -i "s|$tmp/||g" "$out"/five_planners*.* "$out"/paired*.*  # the tables name the joined file: joined.h5
"$py" "$root/scripts/plot_campaign.py" "$tmp/joined.h5" --out "$out" --conisim "$conisim" > /dev/null
echo "$out: campaign.h5 table.* provenance.md five_planners.* paired.*${rescore:+ *_rescored.*} plots"
