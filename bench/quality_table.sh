#!/usr/bin/env bash
# The quality tables of docs/PERFORMANCE.md: every shared mesh remeshed at
# 5,000 vertices in seven configurations, each output measured by the
# independent evaluator qmeval, printed as the markdown tables of the doc.
#
#   bash bench/quality_table.sh [HQUAD] [QMEVAL] [MESH_DIR] > tables.md
#
# HQUAD defaults to build/hquad, QMEVAL to /tmp/qmeval/qmeval (built by
# `bash ../shared/tools/qmeval/build.sh /tmp/qmeval`), MESH_DIR to
# ../shared/data/meshes. Outputs and qmeval's JSON stay in $WORK (default a
# fresh temporary directory), so a table can be checked against its files.
# One run per cell: hquad is deterministic, qmeval samples with a fixed seed.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
hquad="${1:-$root/build/hquad}"
qmeval="${2:-/tmp/qmeval/qmeval}"
meshes="${3:-$root/../shared/data/meshes}"
work="${WORK:-$(mktemp -d)}"
mkdir -p "$work"
for f in "$hquad" "$qmeval"; do
  [[ -x "$f" ]] || { echo "quality_table.sh: $f is not an executable" >&2; exit 1; }
done
[[ -d "$meshes" ]] || { echo "quality_table.sh: no mesh directory $meshes" >&2; exit 1; }

# name -> hquad remesh options
declare -A config=(
  [default]=""
  [nofeat]="--no-features"
  [conf]="--conforming"
  [conf_nofeat]="--conforming --no-features"
  [diam_a0]="--diameter --alpha 0"
  [auto_a0]="--alpha 0"
  [quads]="--quads-only"
)
names=()
for m in "$meshes"/*.obj; do names+=("$(basename "$m" .obj)"); done
for n in "${names[@]}"; do
  for c in "${!config[@]}"; do
    out="$work/${n}_$c.obj"
    # shellcheck disable=SC2086
    "$hquad" remesh "$meshes/$n.obj" "$out" -q ${config[$c]} >/dev/null
    "$qmeval" "$meshes/$n.obj" "$out" --feature-angle 40 --json > "$work/${n}_$c.json"
  done
  echo "quality_table.sh: $n done" >&2
done

/usr/bin/python3 - "$work" "${names[@]}" <<'PY'
import json, sys
work, names = sys.argv[1], sys.argv[2:]
def q(n, c):
    return json.load(open(f"{work}/{n}_{c}.json"))
def feat(d):
    f = d["fidelity"]["features"]
    return "–" if f["input_feature_edges"] == 0 else "%.4f" % f["frac_within_0p2pct"]
def row(*cells):
    print("| " + " | ".join(str(c) for c in cells) + " |")

print("### Default options and `--no-features`\n")
row("mesh", "V", "quad fraction", "mean angle dev.", "Hausdorff %", "features within 0.2%", "inverted",
    "quads, `--no-features`", "Hausdorff %, `--no-features`", "features, `--no-features`")
row(*["---"] + ["---:"] * 9)
for n in names:
    d, e = q(n, "default"), q(n, "nofeat")
    row(n, d["output"]["vertices"], "%.3f" % d["output"]["quad_fraction"],
        "%.2f" % d["output"]["quad_angles"]["mean_abs_dev_deg"], "%.3f" % d["fidelity"]["hausdorff_pct"], feat(d),
        d["fidelity"]["orientation_vs_input"]["inverted_faces"], "%.3f" % e["output"]["quad_fraction"],
        "%.3f" % e["fidelity"]["hausdorff_pct"], feat(e))

print("\n### `--conforming`\n")
row("mesh", "V", "quad fraction", "mean angle dev.", "Hausdorff %", "features within 0.2%", "inverted",
    "degenerate", "mean scaled Jacobian", "quads, `--no-features --conforming`")
row(*["---"] + ["---:"] * 9)
for n in names:
    d, e = q(n, "conf"), q(n, "conf_nofeat")
    row(n, d["output"]["vertices"], "%.3f" % d["output"]["quad_fraction"],
        "%.2f" % d["output"]["quad_angles"]["mean_abs_dev_deg"], "%.3f" % d["fidelity"]["hausdorff_pct"], feat(d),
        d["fidelity"]["orientation_vs_input"]["inverted_faces"], d["output"]["degenerate_faces"],
        "%.3f" % d["output"]["quad_shape"]["scaled_jacobian_mean"], "%.3f" % e["output"]["quad_fraction"])

print("\n### Structure: default / `--quads-only` / `--conforming`\n")
def valence(d):
    h = d["output"]["valence_histogram_interior"]
    other = sum(v for k, v in h.items() if k not in ("3", "4", "5"))
    return "%d/%d/%d" % (h.get("3", 0), h.get("5", 0), other)
row("mesh", "irregular", "valence 3/5/other", "Hausdorff %", "RMS %", "mean angle dev.",
    "inverted, degenerate (quads-only)")
row(*["---"] + ["---:"] * 6)
for n in names:
    ds = [q(n, c) for c in ("default", "quads", "conf")]
    row(n, " / ".join(str(d["output"]["irregular_vertices"]) for d in ds), "; ".join(valence(d) for d in ds),
        " / ".join("%.3f" % d["fidelity"]["hausdorff_pct"] for d in ds),
        " / ".join("%.4f" % d["fidelity"]["rms_sym_pct"] for d in ds),
        " / ".join("%.2f" % d["output"]["quad_angles"]["mean_abs_dev_deg"] for d in ds),
        "%d, %d" % (ds[1]["fidelity"]["orientation_vs_input"]["inverted_faces"], ds[1]["output"]["degenerate_faces"]))

print("\n### Diameter against automatic constraints, `--alpha 0`: quad fraction / Hausdorff %\n")
row("mesh", "diameter", "auto")
row("---", "---", "---")
for n in names:
    d, a = q(n, "diam_a0"), q(n, "auto_a0")
    row(n, "%.3f / %.2f" % (d["output"]["quad_fraction"], d["fidelity"]["hausdorff_pct"]),
        "%.3f / %.2f" % (a["output"]["quad_fraction"], a["fidelity"]["hausdorff_pct"]))

print("\n### Topology of every output (qmeval)\n")
bad = []
for n in names:
    for c in ["default", "nofeat", "conf", "conf_nofeat", "diam_a0", "auto_a0", "quads"]:
        d = q(n, c)
        i, o = d["input"], d["output"]
        ok = (o["manifold"] and o["consistently_oriented"] and o["t_junctions"] == 0 and
              o["euler_characteristic"] == i["euler_characteristic"] and o["boundary_loops"] == i["boundary_loops"] and
              o["closed"] == i["closed"])
        if not ok:
            bad.append(f"{n} ({c})")
print("Manifold, consistently oriented, no T-junction, the input's Euler characteristic and boundary loops: " +
      ("all %d outputs." % (7 * len(names)) if not bad else "not " + ", ".join(bad) + "."))
PY
