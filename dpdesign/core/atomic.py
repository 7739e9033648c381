"""The output layer: every file dpdesign writes goes through :class:`AtomicDirWriter`.

* **All or nothing.** Files are staged as temporary siblings of their targets and committed
  together: the files they replace are first moved aside, then the new ones renamed into
  place; if any step fails, what was renamed is taken back and what was moved aside is
  restored, so the folder is as it was.  An error while staging (or an exception inside the
  ``with`` block) removes the staged files and the folders staging created.
* **Recognisable leftovers.** Temporary files are named ``.dpdesign-tmp-<pid>-...``; a
  process killed before it could clean up (SIGKILL) leaves them behind, and the next writer
  into that folder removes those of processes that no longer run.
* **Only its own files.** A writer with a ``root`` writes nothing outside it; with an
  ``owner`` (a command: ``report``, ``simulate``) it records what it wrote in a manifest
  ``.dpdesign-<owner>.manifest.json`` in ``root``, and a later run of that command into the
  same folder removes the files the previous run listed and this one did not rewrite: its
  own stale outputs, never a file it did not write.
* **Permissions from the umask**, as for any file a program creates (0644 under the usual
  umask 022), also when an existing file is replaced.
* **Clear errors.** Every OS error (the output path is a file, under a file, read-only, too
  long, a dangling link) is an :class:`OutputError` (exit 2) naming the path.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from pathlib import Path

from dpdesign.core.errors import InputError

#: prefix of every temporary file; the pid of the writing process follows
TMP_PREFIX = ".dpdesign-tmp-"
MANIFEST_SCHEMA = "dpdesign.manifest/1"


class OutputError(InputError):
    """An output location that cannot be written (exit 2)."""


def _umask_mode() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def _probe(test, p: Path) -> bool:
    try:
        return bool(test(p))
    except OSError:
        return False


def _os_error(path: Path, exc: OSError, what: str = "a writable output location") -> OutputError:
    if isinstance(exc, (FileExistsError, NotADirectoryError)):
        chain = [path, *path.parents]
        blocker = next((p for p in chain if _probe(Path.exists, p) and not _probe(Path.is_dir, p)), None)
        if blocker is not None:
            return OutputError(str(path), None, f"{what} (a folder, or a path where one can be made)",
                               f"{blocker} is a file")
        if any(_probe(Path.is_symlink, p) and not _probe(Path.exists, p) for p in chain):
            return OutputError(str(path), None, what, "a dangling symbolic link")
    return OutputError(str(path), None, what, exc.strerror or str(exc))


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:   # pragma: no cover - another user's process
        return True
    return True


def remove_leftovers(folder: Path) -> list[Path]:
    """Remove the temporary files of dpdesign processes that no longer run from ``folder``."""
    removed: list[Path] = []
    try:
        entries = list(folder.iterdir()) if folder.is_dir() else []
    except OSError:
        return removed
    for p in entries:
        if not p.name.startswith(TMP_PREFIX):
            continue
        pid_text = p.name[len(TMP_PREFIX):].split("-", 1)[0]
        if pid_text.isdigit() and int(pid_text) != os.getpid() and not _alive(int(pid_text)):
            try:
                p.unlink()
                removed.append(p)
            except OSError:
                pass
    return removed


class AtomicDirWriter:
    """Stage several files and commit them together (module docstring).

    ``root``: the folder the writer may write in (and below); ``owner``: the command, for the
    manifest of what it wrote (needs ``root``).
    """

    def __init__(self, root: str | os.PathLike | None = None, owner: str | None = None) -> None:
        if owner is not None and root is None:
            raise ValueError("an owner needs the root folder its manifest lives in")
        self.root = None if root is None else Path(root)
        self.owner = owner
        self._staged: list[tuple[Path, Path]] = []
        self._created: list[Path] = []
        self._cleaned: set[Path] = set()
        self._mode = _umask_mode()

    # -- staging ------------------------------------------------------------------
    @property
    def staged(self) -> list[Path]:
        """The target paths staged so far, in staging order."""
        return [t for _, t in self._staged]

    def _inside(self, target: Path) -> Path:
        if self.root is None:
            return target
        root = Path(os.path.abspath(self.root))
        full = Path(os.path.abspath(target))
        if full != root and root not in full.parents:
            raise OutputError(str(target), None, f"a file inside the output folder {self.root}", "a path outside it")
        return target

    def _make_dirs(self, folder: Path) -> None:
        missing = []
        p = folder
        while not p.exists() and not p.is_symlink():
            missing.append(p)
            p = p.parent
        folder.mkdir(parents=True, exist_ok=True)
        self._created.extend(reversed(missing))

    def _temporary_beside(self, target: Path) -> tuple[int, str]:
        """A new temporary file beside ``target`` (its folders made, old leftovers removed), open."""
        try:
            self._make_dirs(target.parent)
            if target.parent not in self._cleaned:
                remove_leftovers(target.parent)
                self._cleaned.add(target.parent)
            if target.is_dir():
                raise OutputError(str(target), None, "a file path", "a folder")
        except OSError as exc:
            raise _os_error(target, exc) from None
        try:
            return tempfile.mkstemp(prefix=f"{TMP_PREFIX}{os.getpid()}-", suffix=".part", dir=target.parent)
        except OSError as exc:
            raise _os_error(target.parent, exc) from None

    def check_target(self, path: str | os.PathLike) -> None:
        """Raise now the :class:`OutputError` that staging a file at ``path`` would raise (its folder
        cannot be made or written, ``path`` is a folder or outside ``root``), and leave nothing behind
        (a probe file beside ``path`` and the folders made for it are removed).  For the commands that
        compute for minutes before they write: an unusable output location is refused before the work.

        Parameters
        ----------
        path
            The file the command will write.

        Raises
        ------
        OutputError
            The same error (exit 2) as :meth:`stage_bytes` for that path.
        """
        target = self._inside(Path(path))
        made = len(self._created)
        try:
            fd, tmp = self._temporary_beside(target)
            os.close(fd)
            Path(tmp).unlink(missing_ok=True)
        finally:
            for d in reversed(self._created[made:]):
                with contextlib.suppress(OSError):
                    d.rmdir()
            del self._created[made:]

    def stage_bytes(self, path: str | os.PathLike, data: bytes) -> None:
        target = self._inside(Path(path))
        fd, tmp = self._temporary_beside(target)
        try:
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
            os.chmod(tmp, self._mode)
        except OSError as exc:
            Path(tmp).unlink(missing_ok=True)
            raise _os_error(target, exc) from None
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        self._staged.append((Path(tmp), target))

    def stage_text(self, path: str | os.PathLike, text: str) -> None:
        self.stage_bytes(path, text.encode("utf-8"))

    # -- manifest -----------------------------------------------------------------
    @property
    def manifest_path(self) -> Path | None:
        # an owner always has a root (the constructor refuses one without)
        return None if self.owner is None or self.root is None else self.root / f".dpdesign-{self.owner}.manifest.json"

    def _previous_files(self) -> list[Path]:
        """The files the previous run of this owner recorded (nothing if unreadable)."""
        m, root = self.manifest_path, self.root
        if m is None or root is None:
            return []
        try:
            doc = json.loads(m.read_text()) if m.is_file() else None
        except (OSError, ValueError):
            return []
        if not (isinstance(doc, dict) and doc.get("schema") == MANIFEST_SCHEMA and isinstance(doc.get("files"), list)):
            return []
        out = []
        for rel in doc["files"]:
            if isinstance(rel, str) and rel and not Path(rel).is_absolute() and ".." not in Path(rel).parts:
                out.append(root / rel)
        return out

    # -- commit / abort -----------------------------------------------------------
    def commit(self) -> list[Path]:
        """Rename every staged file into place, all or nothing (module docstring)."""
        moved: list[tuple[Path, Path]] = []    # (target, backup)
        placed: list[Path] = []
        current = self.root or Path(".")
        try:
            stale = self._previous_files() if self.owner is not None else []
            manifest = self.manifest_path
            if manifest is not None and self.root is not None:     # an owner: its manifest
                rel = sorted(str(t.relative_to(self.root)) for t in self.staged if not _same(t, manifest))
                self.stage_text(manifest, json.dumps({"schema": MANIFEST_SCHEMA, "owner": self.owner,
                                                      "files": rel}, indent=1) + "\n")
            for tmp, target in self._staged:
                current = target
                if target.is_dir():
                    raise OutputError(str(target), None, "a file path", "a folder")
                if target.exists() or target.is_symlink():
                    fd, backup_name = tempfile.mkstemp(prefix=f"{TMP_PREFIX}{os.getpid()}-", suffix=".old",
                                                       dir=target.parent)
                    os.close(fd)
                    os.replace(target, backup_name)
                    moved.append((target, Path(backup_name)))
                os.replace(tmp, target)
                placed.append(target)
        except BaseException as exc:
            for target in placed:
                target.unlink(missing_ok=True)
            for target, backup in reversed(moved):
                os.replace(backup, target)
            self.abort()
            if isinstance(exc, OSError):
                raise _os_error(current, exc) from None
            raise
        for _, backup in moved:
            backup.unlink(missing_ok=True)
        written = {Path(os.path.abspath(t)) for t in placed}
        for p in stale:
            if Path(os.path.abspath(p)) not in written and (p.is_file() or p.is_symlink()):
                p.unlink(missing_ok=True)
        self._staged.clear()
        self._created.clear()
        return placed

    def abort(self) -> None:
        """Remove the staged files and the folders staging created."""
        for tmp, _ in self._staged:
            tmp.unlink(missing_ok=True)
        self._staged.clear()
        for d in reversed(self._created):
            with contextlib.suppress(OSError):
                d.rmdir()
        self._created.clear()

    def __enter__(self) -> AtomicDirWriter:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.commit()
        else:
            self.abort()


def _same(a: Path, b: Path | None) -> bool:
    return b is not None and os.path.abspath(a) == os.path.abspath(b)


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    """Write one file atomically (temporary sibling + rename; permissions from the umask)."""
    return write_bytes_atomic(path, text.encode("utf-8"))


def write_bytes_atomic(path: str | os.PathLike, data: bytes) -> Path:
    with AtomicDirWriter() as w:
        w.stage_bytes(path, data)
    return Path(path)
