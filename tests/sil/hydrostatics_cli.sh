#!/usr/bin/env bash
# `detune hydrostatics` (issue 12, "no crash, no nonsense on bad input"):
#  1. the default hull's figures (docs/hull.md: scaled DTC at T = 11.8 m, volume ~70,700 m^3,
#     KB ~6.5 m, BM_T ~8.4 m) within 0.5 % on the volume (the bound for the simplified mesh)
#     and 0.1 m on the lengths, as strict JSON (no NaN, no Infinity);
#  2. every bad mesh and bad argument measured in issue 12 is refused: exit status 1, nothing
#     on stdout, and exactly the expected message on stderr.
# Run from the project root: tests/sil/hydrostatics_cli.sh DETUNE OUT_DIR
set -euo pipefail
detune=$1 out=$2
hull=data/hulls/dtc281.stl
[ -f "$hull" ] || { echo "FAIL: $hull is missing: tools/setup.sh prepares the hull (tools/prepare_hull.py)"; exit 1; }
rm -rf "$out"; mkdir -p "$out"
failures=0

# 1. The default hull's figures.
json=$("$detune" hydrostatics "$hull" --draught 11.8)
echo "$json"
python3 - "$json" <<'PY'
import json, sys
def no_constant(c): raise ValueError("not JSON: " + c)
r = json.loads(sys.argv[1], parse_constant=no_constant)
assert abs(r["volume_m3"] / 70700 - 1) < 0.005, r
assert abs(r["cob_m"][2] - 6.5) < 0.1, r
assert abs(r["bm_t_m"] - 8.4) < 0.1, r
PY

# 2. refused MESSAGE ARGS...: detune hydrostatics ARGS exits 1 with "detune: error: MESSAGE".
refused() {
  local want="detune: error: $1"; shift
  local stdout rc=0
  stdout=$("$detune" hydrostatics "$@" 2>"$out/stderr") || rc=$?
  local got; got=$(cat "$out/stderr")
  if [ "$rc" -ne 1 ] || [ -n "$stdout" ] || [ "$got" != "$want" ]; then
    echo "FAIL: detune hydrostatics $*"
    echo "  exit $rc (want 1), stdout '$stdout'"
    echo "  stderr: $got"
    echo "  want:   $want"
    failures=$((failures + 1))
  else
    echo "ok: detune hydrostatics $* -> exit 1: ${got#detune: error: }"
  fi
}

tetra_v='v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\n'
tetra_f='f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n'
printf "$tetra_v$tetra_f" > "$out/tetra.obj"
printf "${tetra_v}v 0 0 -1e30\n$tetra_f" > "$out/unused.obj"
printf 'v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 nan\n'"$tetra_f" > "$out/nan.obj"
# Binary STL of the tetrahedron with facet 1's last vertex NaN, and with a count of 5.
python3 - "$out" <<'PY'
import struct, sys
nan = float("nan")
facets = [((0, 0, -1), [(0, 0, 0), (0, 10, 0), (10, 0, 0)]),
          ((0, -1, 0), [(0, 0, 0), (10, 0, 0), (0, 0, nan)]),
          ((-1, 0, 0), [(0, 0, 0), (0, 0, 10), (0, 10, 0)]),
          ((1, 1, 1), [(10, 0, 0), (0, 10, 0), (0, 0, 10)])]
def stl(count):
    b = b"tetra".ljust(80, b" ") + struct.pack("<I", count)
    for n, vs in facets:
        b += struct.pack("<3f", *n) + b"".join(struct.pack("<3f", *v) for v in vs) + b"\0\0"
    return b
open(sys.argv[1] + "/nan.stl", "wb").write(stl(4))
open(sys.argv[1] + "/count.stl", "wb").write(stl(5))
PY
: > "$out/empty.stl"

above="m (keel to its highest point): the hull would be fully submerged, and the hydrostatics of a floating hull are not defined there"
# Before: volume 0, GM -4.5e17 m, "converged": true (exit 0).
refused "$out/unused.obj:5: vertex 5: vertex (0, 0, -1e+30) is used by no facet; an unused vertex would still count in the hull's extent (keel, depth)" \
  "$out/unused.obj" --mass 100000 --cg 2,2,2
# Before: volume -3312058368 m^3; and "cob_m": [-nan, -nan, -nan] (exit 0).
refused "draught 1e+20 m is above the hull's depth 24.00480461 $above" "$hull" --draught 1e20
refused "draught 1e+300 m is above the hull's depth 24.00480461 $above" "$hull" --draught 1e300
refused "--draught '0': must be > 0 m" "$hull" --draught 0
refused "--draught 'nan': expected a finite number in m" "$hull" --draught nan
# Before: "normals point inwards (signed volume nan m^3 <= 0)".
refused "$out/nan.stl: facet 1 (byte 134): vertex 2 has a non-finite coordinate (NaN or Inf)" "$out/nan.stl" --draught 1
refused "$out/nan.obj:4: vertex 4: coordinate 'nan' is not a finite number" "$out/nan.obj" --draught 1
# Before: "cg: must be finite (got 0.000000)"; and "1,1,1x" was taken as 1,1,1.
refused "--cg X 'nan': expected a finite number in m" "$out/tetra.obj" --mass 100000 --cg nan,0,12
refused "--cg Z '1x': expected a finite number in m" "$out/tetra.obj" --mass 100000 --cg 1,1,1x
refused "--cg '1,1': expected X,Y,Z in metres (three numbers)" "$out/tetra.obj" --mass 100000 --cg 1,1
refused "--mass 'nan': expected a finite number in kg" "$out/tetra.obj" --mass nan --cg 1,1,1
refused "--mass '-5': must be > 0 kg" "$out/tetra.obj" --mass -5 --cg 1,1,1
refused "--mass and --cg go together (the CG as X,Y,Z in the mesh file's frame, m)" "$hull" --mass 1e7
# Before: "converged": true with the hull out of the water (volume 0), exit 0.
refused "static equilibrium not found: after 3 Newton iterations the residuals are heave force 16.7 m^3, roll moment 0 m^4, pitch moment 0 m^4 (over rho g; tolerances 1.67e-08, 1.67e-07, 1.67e-07): no result" \
  "$out/tetra.obj" --mass 17083.3 --cg 0,0,20
# Before: "converged": false, but exit 0 with the figures of wherever Newton stopped.
refused "static equilibrium not found: after 50 Newton iterations the residuals are heave force 7.05 m^3, roll moment 42.3 m^4, pitch moment 41.1 m^4 (over rho g; tolerances 1.67e-08, 1.67e-07, 1.67e-07): no result" \
  "$out/tetra.obj" --mass 17083.3 --cg 0,0,5
refused "$out/empty.stl: empty file" "$out/empty.stl" --draught 1
refused "$out/count.stl: binary STL header says 5 facets (84 + 50 x 5 = 334 bytes) but the file has 284 bytes (truncated, or not STL: ASCII STL begins with 'solid')" \
  "$out/count.stl" --draught 1

# Stability (issue 14): GZ curves need the loading and a wave that does not break.
loading=(--mass 7.7358e7 --cg 140.5,0,12.1)
refused "--wave-length and --wave-height go together (a regular head wave, m)" "$hull" "${loading[@]}" --wave-length 281
refused "--wave-height '50': must be in [0, wave length / 7) m (a steeper wave breaks)" \
  "$hull" "${loading[@]}" --wave-length 281 --wave-height 50
refused "a wave needs the loading: --mass KG --cg X,Y,Z (GZ is at constant displacement)" \
  "$hull" --draught 11.8 --wave-length 281 --wave-height 5
refused "--crest-at needs --wave-length and --wave-height" "$hull" "${loading[@]}" --crest-at 100
refused "--heel-step '0': must be in (0, --heel-max] deg" "$hull" "${loading[@]}" --heel-step 0
refused "--heel-max '90': must be in (0, 90) deg" "$hull" "${loading[@]}" --heel-max 90
refused "--rho '-1': must be > 0 kg/m^3" "$hull" --draught 11.8 --rho -1
refused "--ship gives the hull, its convention, the loading and the water: no MESH, --draught, --mass, --cg, --rho or --convention" \
  --ship data/ships/dtc281.toml --rho 1000

# A draught at the hull's depth is answered, with a warning on stderr and in the JSON.
json=$("$detune" hydrostatics "$hull" --draught 24.00480461 2>"$out/stderr")
python3 - "$json" "$(cat "$out/stderr")" <<'PY'
import json, sys
r, err = json.loads(sys.argv[1]), sys.argv[2]
want = ("draught 24.0048 m is at or above the hull's depth 24.0048 m: the deck is awash, and the waterplane "
        "figures (BM, GM, LCF) are not those of a floating ship")
assert r["warnings"] == [want], r["warnings"]
assert err == "detune: warning: " + want, err
PY

# The loaded hull's GZ curve and its variation on a head wave of lambda = Lpp, H = 14 m.
json=$("$detune" hydrostatics "$hull" "${loading[@]}" --heel-step 10 --wave-length 281 --wave-height 14)
python3 - "$json" <<'PY'
import json, sys
r = json.loads(sys.argv[1])
assert [p["heel_deg"] for p in r["gz_curve"]] == [0, 10, 20, 30, 40, 50, 60], r["gz_curve"]
assert [p["heel_deg"] for p in r["gz_curve_wave"]] == [0, 10, 20, 30, 40, 50, 60], r["gz_curve_wave"]
assert abs(r["displacement_t"] - 77358) < 1e-3, r["displacement_t"]
# The small-angle GZ is GM sin(phi) (+ O(phi^3)): at 10 deg within 20 % of GM_T sin(10 deg).
import math
gz10 = r["gz_curve"][1]["gz_m"]
assert abs(gz10 / (r["gm_t_m"] * math.sin(math.radians(10))) - 1) < 0.2, (gz10, r["gm_t_m"])
# On the crest amidships the flared container ship loses GM, in the trough it gains it.
gm = r["gm_variation_m"]
assert gm["crest_amidships"] < r["gm_t_m"] - 0.2 < r["gm_t_m"] + 0.2 < gm["trough_amidships"], (gm, r["gm_t_m"])
assert r["warnings"] == []
PY

[ "$failures" -eq 0 ] || { echo "$failures case(s) failed"; exit 1; }
echo "all refusals as expected"
