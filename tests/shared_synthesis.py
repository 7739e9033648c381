"""The shipped design specs synthesised once per test run, shared by every pytest-xdist worker.

``dpdesign synth`` of a set of shipped specs writes its gain files into one folder of the run's
base temporary directory.  Two sets: ``all`` (:data:`SPECS`: every controller spec and every
observer spec without ``loop_design``; those run a search of about a minute each: they are parsed,
not synthesised, here), about 100 s on one core, for the slow tier; and ``quick``
(:data:`QUICK_SPECS`: the PID and high-AFB thesis designs, the backstepping design that reads the
PID spec, and the hand-tuned observers), about 20 s, for the regression tests of the README's fast
test command, which need gain files of shipped specs but not all of them.  The first worker to need
them takes a lock (an atomic ``mkdir``) and runs the synthesis in-process, counting the YAML
files it opens (an audit hook, for tests/test_architecture.py); the others wait for its
``done.json`` (or its ``failed.txt``; if the lock holder dies without writing either, its
``owner.pid`` names a process that no longer exists and the waiters fail at once).  The regression tests then compare
these gain files (``dpdesign regress --gains``) instead of each re-synthesising the same specs.
"""

from __future__ import annotations

import json
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ALL_SPECS = (sorted((ROOT / "specs" / "controllers").glob("*.yaml"))
             + sorted((ROOT / "specs" / "observers").glob("*.yaml")))
LOOP_SPECS = [p for p in ALL_SPECS if "loop_design:" in p.read_text()]
SPECS = [p for p in ALL_SPECS if p not in LOOP_SPECS]
#: the fast tier's set: regress tests compare cs2-pid and cs2-afb-high (:data:`QUICK_CONTROLLERS`)
QUICK_CONTROLLERS = [ROOT / "specs" / "controllers" / f"cs2-{n}.yaml" for n in ("pid", "afb-high")]
QUICK_SPECS = (QUICK_CONTROLLERS + [ROOT / "specs" / "controllers" / "cs2-backstepping.yaml"]
               + [p for p in SPECS if p.parent.name == "observers"])
SETS = {"all": SPECS, "quick": QUICK_SPECS}
WAIT_S = 1800.0


@dataclass(frozen=True)
class SharedSynthesis:
    """What the one ``dpdesign -q synth SPECS -o gains`` gave."""

    gains: Path                 # the folder of <name>.gains.yaml
    exit_code: int
    output: str
    opens: dict[Path, int]      # YAML file under specs/ -> times opened during the synth


def count_opens(run) -> dict[Path, int]:
    """How often ``run()`` opens each YAML file under specs/ (an audit hook; audit hooks cannot be
    removed, so this one goes quiet once ``run`` returns)."""
    opened: list[Path] = []
    active = [True]

    def hook(event, args):
        if active[0] and event == "open" and isinstance(args[0], (str, bytes, Path)):
            p = Path(args[0] if not isinstance(args[0], bytes) else args[0].decode())
            if p.suffix == ".yaml" and ROOT / "specs" in p.resolve().parents:
                opened.append(p.resolve())

    sys.addaudithook(hook)
    try:
        run()
    finally:
        active[0] = False
    return {p: opened.count(p) for p in set(opened)}


def _synthesise(folder: Path, specs: list[Path]) -> SharedSynthesis:
    from typer.testing import CliRunner

    from dpdesign.cli import app

    gains = folder / "gains"
    out = {}

    def run():
        out["res"] = CliRunner().invoke(app, ["-q", "synth", *map(str, specs), "-o", str(gains)])

    opens = count_opens(run)
    res = out["res"]
    return SharedSynthesis(gains, res.exit_code, res.output, opens)


def _alive(pid_text: str) -> bool:
    """Whether the process ``pid_text`` exists (a pid not yet written counts as alive)."""
    try:
        os.kill(int(pid_text), 0)
    except ValueError:
        return True
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def shared_synthesis(base: Path, which: str = "all") -> SharedSynthesis:
    """The run's shared synthesis of the set ``which`` (:data:`SETS`) under ``base`` (made by the
    first caller, waited for by the rest)."""
    folder = base / f"shared-synthesis-{which}"
    done, failed = folder / "done.json", folder / "failed.txt"
    try:
        folder.mkdir()
        mine = True
    except FileExistsError:
        mine = False
    if mine:
        (folder / "owner.pid").write_text(str(os.getpid()))
        try:
            s = _synthesise(folder, SETS[which])
        except BaseException as e:   # the waiting workers must not hang on a crash
            failed.write_text(f"{type(e).__name__}: {e}")
            raise
        tmp = folder / "done.json.tmp"
        tmp.write_text(json.dumps({"exit_code": s.exit_code, "output": s.output,
                                   "opens": {str(p): n for p, n in s.opens.items()}}))
        tmp.replace(done)
        return s
    t0 = time.monotonic()
    while not done.exists():
        if failed.exists():
            raise RuntimeError(f"the shared synthesis failed in another worker: {failed.read_text()}")
        owner = folder / "owner.pid"
        if owner.exists() and not _alive(owner.read_text()) and not done.exists():
            raise RuntimeError(f"the worker making the shared synthesis in {folder} died (pid {owner.read_text()})")
        if time.monotonic() - t0 > WAIT_S:
            raise TimeoutError(f"no shared synthesis in {folder} after {WAIT_S:.0f} s")
        time.sleep(0.5)
    d = json.loads(done.read_text())
    return SharedSynthesis(folder / "gains", d["exit_code"], d["output"], {Path(p): n for p, n in d["opens"].items()})
