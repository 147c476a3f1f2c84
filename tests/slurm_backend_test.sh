#!/usr/bin/env bash
# `campaign --backend slurm` against a real one-node Slurm on this machine
# (tests/slurm_fixture.sh): submit, follow, collect, and the same campaign.csv
# as the local backend apart from the wall-time columns. Needs root and
# Debian's slurmctld, slurmd, slurm-client and munge; else skips (exit 77).
# Usage: slurm_backend_test.sh BEAMGUIDE SOURCE_DIR
set -euo pipefail
tool="$1"; src="$2"
if [ "$(id -u)" -ne 0 ]; then echo "skip: the Slurm fixture runs its daemons as root"; exit 77; fi
for b in munged mungekey slurmctld slurmd sbatch squeue sinfo; do
  command -v "$b" > /dev/null || { echo "skip: $b not installed (scripts/setup installs Slurm and munge)"; exit 77; }
done
dir="$(mktemp -d)"
trap '"$src/tests/slurm_fixture.sh" stop "$dir/cluster" || true; rm -rf "$dir"' EXIT
mkdir "$dir/cluster"
"$src/tests/slurm_fixture.sh" start "$dir/cluster"
export SLURM_CONF="$dir/cluster/slurm.conf"

cat > "$dir/tiny.yaml" <<YAML
name: tiny_slurm
seed: 3
seeds_per_point: 1
set: [duration_s=0.3]
variants:
  - {name: endpoint, scenario: $src/sim/loop/scenarios/impulse_endpoint.yaml}
grid:
  - {key: arm.initial_q2_deg, values: [60, 80, 100, 120]}
YAML
"$tool" campaign "$dir/tiny.yaml" --out "$dir/local" --jobs 2 --no-plots --quiet > "$dir/local.txt"
# 4 runs in 2 array tasks on the node's 2 CPUs
if ! timeout 300 "$tool" campaign "$dir/tiny.yaml" --out "$dir/slurm" --backend slurm --slurm-runs-per-task 2 \
       --slurm-mem 100M --slurm-time 00:05:00 --slurm-poll 0.5 --no-plots > "$dir/slurm.txt" 2>&1; then
  cat "$dir/slurm.txt"; tail -n 20 "$dir/cluster/"*.log; exit 1
fi
cat "$dir/slurm.txt"
for want in "submitted job " "4 runs, 4 ok, 0 failed, 0 missing" ": 0 of 2 array tasks failed"; do
  grep -qF -- "$want" "$dir/slurm.txt" || { echo "missing: $want"; exit 1; }
done
without_wall_time() { sed -E 's/,[^,]*,[^,]*$//' "$1"; }
if ! diff <(without_wall_time "$dir/local/campaign.csv") <(without_wall_time "$dir/slurm/campaign.csv"); then
  echo "campaign.csv differs between the local and the Slurm backend (above)"; exit 1
fi
echo "campaign.csv of the Slurm backend equals the local one apart from wall time: ok"

# a failing run fails its array task: reported by number with its log, exit 5 (the
# settle band is the slowest axis: task 0 holds the two good runs, task 1 the bad)
sed -e 's/^name: tiny_slurm/name: tiny_failing/' \
    -e 's/^  - {key: arm.initial_q2_deg, values: \[60, 80, 100, 120\]}/  - {key: metrics.settle_band_m, values: [0.00012, -1]}\n  - {key: arm.initial_q2_deg, values: [60, 80]}/' \
    "$dir/tiny.yaml" > "$dir/failing.yaml"
set +e
timeout 300 "$tool" campaign "$dir/failing.yaml" --out "$dir/failing" --backend slurm --slurm-runs-per-task 2 \
  --slurm-mem 100M --slurm-poll 0.5 --no-plots > "$dir/failing.txt" 2>&1
rc=$?
set -e
cat "$dir/failing.txt"
[ "$rc" -eq 5 ] || { echo "a Slurm campaign with failed runs exited $rc, not 5"; exit 1; }
for want in "4 runs, 2 ok, 2 failed, 0 missing" "  failed array task 1: " "/slurm/task-1.out)" \
            ": 1 of 2 array tasks failed"; do
  grep -qF -- "$want" "$dir/failing.txt" || { echo "missing: $want"; exit 1; }
done
if grep -qF "failed array task 0" "$dir/failing.txt"; then echo "task 0 (its runs ok) reported failed"; exit 1; fi
echo "failed array task reported, exit 5: ok"

# --no-wait returns with the job id; `campaign gather DIR` gathers once the job has left the queue
"$tool" campaign "$dir/tiny.yaml" --out "$dir/nowait" --backend slurm --slurm-tasks 1 --slurm-mem 100M \
  --no-wait --no-plots > "$dir/nowait.txt"
job="$(sed -n 's/^submitted job \([0-9]*\)$/\1/p' "$dir/nowait.txt")"
[ -n "$job" ] || { cat "$dir/nowait.txt"; echo "--no-wait printed no job id"; exit 1; }
for _ in $(seq 600); do [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break; sleep 0.5; done
grep -qF "collect: beamguide campaign gather $dir/nowait" "$dir/nowait.txt" || { cat "$dir/nowait.txt"; exit 1; }
(cd / && "$tool" campaign gather "$dir/nowait" --no-plots) > "$dir/collect.txt"
grep -qF "4 runs, 4 ok, 0 failed, 0 missing" "$dir/collect.txt" || { cat "$dir/collect.txt"; exit 1; }
echo "--no-wait then campaign gather: ok"
