#!/bin/sh
# `mpirun -n 3 wheeltrack calibrate SPEC` against the serial run of the same spec: the result
# folders must agree bit for bit but for the timing (calibration.json's wall_time_s,
# evaluations.csv's wall_time_s column), and so must the exit codes; the worker ranks print
# nothing on stdout. core/problem.h (SetColumnExecutor), cli/calibrate.cc.
# Usage: calibrate_ranks_check.sh MPIEXEC NUMPROC_FLAG WHEELTRACK columns|starts SPEC
#        [--set key=value ...]   (the mode: what rank 0 must say it spread over the ranks)
set -u
mpirun="$1 --allow-run-as-root --oversubscribe $2" wheeltrack=$3 mode=$4 spec=$5
shift 5
case $mode in
  columns) what="the Jacobian's model columns" ;;
  starts) what="the starts" ;;
  *) echo "unknown mode $mode"; exit 2 ;;
esac
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $1"; for f in "$work"/*.err; do echo "--- $f"; tail -20 "$f"; done; exit 1; }

# One thread per process in both runs: the serial run's evaluation log is then in column order,
# which the distributed run keeps.
"$wheeltrack" calibrate "$spec" --set optimizer.threads=1 "$@" --out "$work/serial" \
  >"$work/serial.out" 2>"$work/serial.err"
serial_code=$?
$mpirun 3 "$wheeltrack" calibrate "$spec" --set optimizer.threads=1 "$@" --out "$work/ranks" \
  >"$work/ranks.out" 2>"$work/ranks.err"
ranks_code=$?
[ "$serial_code" -eq "$ranks_code" ] || fail "exit code $ranks_code on 3 ranks, $serial_code serial"
grep -q "calibrate: $what over 3 processes" "$work/ranks.err" || fail "$what did not go over 3 ranks"
! grep -q "processes (" "$work/serial.err" || fail "the serial run used an executor"
[ -f "$work/serial/calibration.json" ] || fail "the serial run wrote no calibration.json"

# The report on stdout once (rank 0), equal to the serial one but for the wall time and folder.
sed -e 's/, [^ ]* s$/, T s/' -e "s|$work/serial|OUT|" "$work/serial.out" >"$work/serial.report"
sed -e 's/, [^ ]* s$/, T s/' -e "s|$work/ranks|OUT|" "$work/ranks.out" >"$work/ranks.report"
cmp -s "$work/serial.report" "$work/ranks.report" || fail "stdout differs: $(diff "$work/serial.report" "$work/ranks.report" | head -5)"

/usr/bin/python3 - "$work/serial" "$work/ranks" <<'EOF' || fail "the result folders differ"
import json, os, sys
serial, ranks = sys.argv[1], sys.argv[2]
def untimed(value):
    """calibration.json without its timing fields (keys ending in wall_s / wall_time_s)."""
    if isinstance(value, dict):
        return {k: untimed(v) for k, v in value.items() if not k.endswith(("wall_s", "wall_time_s"))}
    if isinstance(value, list):
        return [untimed(v) for v in value]
    return value
files = sorted(os.listdir(serial))
if files != sorted(os.listdir(ranks)):
    sys.exit("files: %s against %s" % (os.listdir(serial), os.listdir(ranks)))
for name in files:
    a = open(os.path.join(serial, name)).read()
    b = open(os.path.join(ranks, name)).read()
    if name == "calibration.json":
        # The JSON writer prints shortest round-trip numbers: equal floats are equal bits.
        ja, jb = untimed(json.loads(a)), untimed(json.loads(b))
        if ja != jb:
            for k in ja:
                if ja.get(k) != jb.get(k):
                    print("calibration.json: %s: %s against %s" % (k, ja.get(k), jb.get(k)))
            sys.exit(1)
        print("calibration.json: cost %r, %d evaluations, %d simulations, exit-relevant "
              "success=%s" % (ja["cost"], ja["evaluations"], ja["simulations"], ja["success"]))
    elif name == "evaluations.csv":
        ra = [line.rsplit(",", 1)[0] for line in a.splitlines()]
        rb = [line.rsplit(",", 1)[0] for line in b.splitlines()]
        if ra != rb:
            sys.exit("evaluations.csv differs (first at row %d)" %
                     next(i for i, (x, y) in enumerate(zip(ra + [""], rb + [""])) if x != y))
    elif name != ".wheeltrack-run.json" and a != b:
        sys.exit(name + " differs")
EOF
echo "ok: calibrate on 3 ranks = serial (exit code $serial_code)"
