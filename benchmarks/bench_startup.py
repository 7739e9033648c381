"""Start-up cost of the command line, whole processes: ``dpdesign --version`` and
``dpdesign rmax check`` of one gain file, for this tree and for a baseline commit measured in
the same run (the tree before the layered restructure, aa0f16e, by default).

Each command runs ``--repeat`` times per tree (interleaved, so load on the machine affects
both alike) as ``python -c "from dpdesign.cli import main; main()"`` with the tree first on
PYTHONPATH and a neutral working directory; the median wall time is reported with the
ratio to the baseline.  Targets: ``--version`` under 0.3 s, ``rmax check`` under 0.8 s.

Run:  python benchmarks/bench_startup.py [--baseline REV] [--repeat N]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GAIN_FILE = ROOT / "tests" / "golden" / "cs2-pid.gains.yaml"
TARGETS_S = {"--version": 0.3, "rmax check": 0.8}
LAUNCH = "import sys; sys.argv[0] = 'dpdesign'; from dpdesign.cli import main; main()"


def export_tree(rev: str, dest: Path) -> Path:
    """The package of commit ``rev`` unpacked into ``dest`` (git archive; no worktree)."""
    archive = dest / "tree.tar"
    with archive.open("wb") as fh:
        subprocess.run(["git", "-C", str(ROOT), "archive", rev, "dpdesign"], stdout=fh, check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(dest / "tree", filter="data")
    return dest / "tree"


def run_once(tree: Path, args: list[str], cwd: Path) -> float:
    env = {**os.environ, "PYTHONPATH": str(tree)}
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", LAUNCH, *args], cwd=cwd, env=env, capture_output=True, text=True)
    elapsed = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"{tree}: dpdesign {' '.join(args)} exited {proc.returncode}: {proc.stderr.strip()}")
    return elapsed


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default="aa0f16e", help="commit to compare with (default: aa0f16e)")
    ap.add_argument("--repeat", type=int, default=7, help="runs per command and tree (median reported)")
    opts = ap.parse_args()
    commands = {"--version": ["--version"], "rmax check": ["-q", "rmax", "check", str(GAIN_FILE)]}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        trees = {"current": ROOT, f"baseline {opts.baseline}": export_tree(opts.baseline, tmp)}
        neutral = tmp / "cwd"
        neutral.mkdir()
        for tree in trees.values():   # warm the file cache and the byte-code of both trees
            for args in commands.values():
                run_once(tree, args, neutral)
        times = {(t, c): [] for t in trees for c in commands}
        for _ in range(opts.repeat):
            for c, args in commands.items():
                for t, tree in trees.items():
                    times[(t, c)].append(run_once(tree, args, neutral))
    base = f"baseline {opts.baseline}"
    print(f"whole-process wall time, median of {opts.repeat} (s); python {sys.version.split()[0]}")
    print(f"{'command':<12} {'current':>9} {'baseline':>9} {'ratio':>7} {'target':>7}  verdict")
    ok = True
    for c in commands:
        cur, ref = statistics.median(times[("current", c)]), statistics.median(times[(base, c)])
        met = cur < TARGETS_S[c]
        ok &= met
        print(f"{c:<12} {cur:>9.3f} {ref:>9.3f} {cur / ref:>7.2f} {TARGETS_S[c]:>7.1f}  {'met' if met else 'MISSED'}")
    raise SystemExit(0 if ok else 1)


if __name__ == "__main__":
    main()
