"""Atomic file output: write to a temporary file in the target folder, then rename.

A failure at any point leaves no partial file behind (brief: "no half-written
output file").
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` to ``path`` atomically (same-directory temp file + os.replace)."""
    return write_bytes_atomic(path, text.encode("utf-8"))


def write_bytes_atomic(path: str | os.PathLike, data: bytes) -> Path:
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return target


class AtomicDirWriter:
    """Collect several files and commit them together.

    Files are staged as temporary siblings; ``commit`` renames them all, and
    ``abort`` (or an exception inside the ``with`` block) removes them and the folders
    staging created.  Files passed to :meth:`remove_on_commit` (stale outputs of an earlier
    run) are deleted after a successful commit unless they were just written.
    """

    def __init__(self) -> None:
        self._staged: list[tuple[str, Path]] = []
        self._created: list[Path] = []
        self._stale: list[Path] = []

    def _make_dirs(self, folder: Path) -> None:
        missing = []
        p = folder
        while not p.exists():
            missing.append(p)
            p = p.parent
        folder.mkdir(parents=True, exist_ok=True)
        self._created.extend(reversed(missing))

    @property
    def staged(self) -> list[Path]:
        """The target paths staged so far, in staging order."""
        return [t for _, t in self._staged]

    def remove_on_commit(self, paths) -> None:
        self._stale.extend(Path(p) for p in paths)

    def stage_bytes(self, path: str | os.PathLike, data: bytes) -> None:
        target = Path(path)
        self._make_dirs(target.parent)
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        self._staged.append((tmp, target))

    def stage_text(self, path: str | os.PathLike, text: str) -> None:
        self.stage_bytes(path, text.encode("utf-8"))

    def commit(self) -> list[Path]:
        done = []
        for tmp, target in self._staged:
            os.replace(tmp, target)
            done.append(target)
        self._staged.clear()
        written = {p.resolve() for p in done}
        for p in self._stale:
            if p.resolve() not in written:
                p.unlink(missing_ok=True)
        self._stale.clear()
        self._created.clear()
        return done

    def abort(self) -> None:
        for tmp, _ in self._staged:
            Path(tmp).unlink(missing_ok=True)
        self._staged.clear()
        for d in reversed(self._created):
            try:
                d.rmdir()
            except OSError:
                pass
        self._created.clear()
        self._stale.clear()

    def __enter__(self) -> "AtomicDirWriter":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.commit()
        else:
            self.abort()
