"""A command's outputs as one unit (:func:`transaction`): every file is
written into a private staging folder, and moved into place only when the
whole command succeeded. On any error (or Ctrl-C, or SIGTERM through the
CLI) nothing at the output paths changes; a SIGKILL leaves at most a hidden
``.armduet-stage-*`` folder, removed by the next run in the same place.
(:mod:`armduet.outputs` writes the files.)"""

from __future__ import annotations

import contextlib
import os
import secrets
import shutil
import socket
from collections.abc import Iterator
from pathlib import Path

from armduet.errors import OutputError

STAGE_PREFIX = ".armduet-stage-"


def describe_oserror(err: OSError) -> str:
    return err.strerror or str(err)


#: Transactions in progress in this process, so that messages name the
#: output path a user gave, not the private staging path written to.
_ACTIVE: list[Transaction] = []


def shown(path: str | Path) -> str:
    """``path`` as the user knows it: a staged path is shown where it will end up."""
    for tx in reversed(_ACTIVE):
        final = tx.final(path)
        if final != Path(path):
            return str(final)
    return str(path)


def _host() -> str:
    return "".join(c if c.isalnum() else "_" for c in socket.gethostname())[:32] or "host"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True
    return True


def _clean_stale(folder: Path) -> None:
    """Removes staging folders left in ``folder`` by killed armduet processes of this host."""
    prefix = f"{STAGE_PREFIX}{_host()}-"
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return
    for e in entries:
        if not e.name.startswith(prefix):
            continue
        try:
            pid = int(e.name[len(prefix) :].split("-")[0])
        except ValueError:
            continue
        if pid != os.getpid() and not _alive(pid):
            shutil.rmtree(e.path, ignore_errors=True)


def _nearest_existing(path: Path) -> Path:
    p = path
    while not os.path.lexists(p):
        if p.parent == p:
            break
        p = p.parent
    return p


@contextlib.contextmanager
def _locked(folder: Path) -> Iterator[None]:
    """An exclusive advisory lock on ``folder`` (POSIX flock), so that
    concurrent armduet commits into one place happen one after the other.
    Best effort: where locking is not possible the commit still proceeds."""
    fd = None
    try:
        import fcntl

        fd = os.open(folder, os.O_RDONLY)
        fcntl.flock(fd, fcntl.LOCK_EX)
    except (ImportError, OSError):
        if fd is not None:
            os.close(fd)
        fd = None
    try:
        yield
    finally:
        if fd is not None:
            os.close(fd)  # closing releases the lock


class _Stage:
    """A private staging folder for the outputs that go into ``target`` (a folder).

    It lives on the target's file system, so that moving files into place is a
    rename: for an output folder that exists, beside it (in its parent, so
    that even a SIGKILL leaves the folder itself untouched), or inside it when
    it is a mount point or its parent is not writable; for the folder of an
    output file, inside that folder (beside the file); for a folder still to
    be made, in its nearest existing ancestor."""

    def __init__(self, target: Path, label: str, beside: bool) -> None:
        self.target = target
        if os.path.lexists(target) and not target.is_dir():
            raise OutputError(f"{label}: {target} is a file, not a folder")
        if target.is_dir():
            parent = target.parent
            ok_beside = beside and not os.path.ismount(target) and os.access(parent, os.W_OK | os.X_OK)
            anchor = parent if ok_beside and parent != target else target
        else:
            anchor = _nearest_existing(target)
        if not anchor.is_dir():
            raise OutputError(f"{label}: cannot be created, {anchor} is a file, not a folder")
        _clean_stale(anchor)
        name = f"{STAGE_PREFIX}{_host()}-{os.getpid()}-{secrets.token_hex(6)}"
        self.path = anchor / name
        try:
            os.mkdir(self.path, 0o777)
        except OSError as err:
            raise OutputError(f"{label}: cannot write in {anchor} ({describe_oserror(err)})") from None

    def _conflicts(self) -> list[str]:
        """Staged entries whose destination is of the other kind (file vs folder)."""
        out = []
        if not self.target.is_dir():
            return out
        for root, dirs, files in os.walk(self.path):
            rel = Path(root).relative_to(self.path)
            for d in dirs:
                dest = self.target / rel / d
                if os.path.lexists(dest) and not dest.is_dir():
                    out.append(f"{dest} is a file, a folder is written there")
            for f in files:
                dest = self.target / rel / f
                if dest.is_dir():
                    out.append(f"{dest} is a folder, a file is written there")
        return out

    def commit(self) -> None:
        parent = self.target.parent
        parent.mkdir(parents=True, exist_ok=True)
        with _locked(parent):
            if not os.path.lexists(self.target):
                try:
                    os.rename(self.path, self.target)
                    return
                except OSError:
                    pass  # created meanwhile by another writer: merge below
            for root, dirs, files in os.walk(self.path):
                rel = Path(root).relative_to(self.path)
                dest_dir = self.target / rel
                dest_dir.mkdir(exist_ok=True)
                for f in files:
                    os.replace(Path(root) / f, dest_dir / f)
            shutil.rmtree(self.path, ignore_errors=True)

    def abort(self) -> None:
        shutil.rmtree(self.path, ignore_errors=True)


class Transaction:
    """Outputs written as one unit: :meth:`file` and :meth:`folder` return
    private staging paths to write to; :meth:`commit` moves everything into
    place, :meth:`abort` removes it. Use through :func:`transaction`."""

    def __init__(self) -> None:
        self._stages: dict[Path, _Stage] = {}
        self._finals: list[tuple[Path, Path]] = []
        self._claimed: dict[Path, tuple[str, str]] = {}
        self.done = False

    def _claim(self, path: Path, kind: str, what: str) -> Path:
        final = Path(os.path.abspath(path))
        if final in self._claimed:
            _, other = self._claimed[final]
            raise OutputError(f"{path}: given both as the {other} and as the {what}; give different paths")
        self._claimed[final] = (kind, what)
        return final

    def reserve(self, path: str | Path, what: str) -> None:
        """Claims ``path`` (a sidecar a writer puts beside a file) so that no other output may take it."""
        self._claim(Path(path), "file", what)

    def _stage(self, folder: Path, label: str, beside: bool) -> _Stage:
        key = Path(os.path.abspath(folder))
        if key not in self._stages:
            self._stages[key] = _Stage(key, label, beside)
        return self._stages[key]

    def file(self, path: str | Path, what: str = "output file") -> Path:
        """A staging path for the file ``path`` (its sidecars may be written beside it)."""
        p = Path(path)
        if str(path) in ("", ".", "..") or p.name in ("", ".", ".."):
            raise OutputError(f"{what} {str(path)!r}: not a file name")
        if p.is_dir():
            raise OutputError(f"{p}: is a folder; the {what} is a file")
        final = self._claim(p, "file", what)
        stage = self._stage(p.parent, str(p), beside=False)
        staged = stage.path / p.name
        self._finals.append((staged, final))
        return staged

    def folder(self, path: str | Path, what: str = "output folder") -> Path:
        """A staging folder standing for the folder ``path``."""
        p = Path(path)
        if str(path) == "":
            raise OutputError(f"{what} {str(path)!r}: not a folder name")
        if os.path.lexists(p) and not p.is_dir():
            raise OutputError(f"{p}: is a file; the {what} is a folder")
        final = self._claim(p, "folder", what)
        stage = self._stage(p, str(p), beside=True)
        self._finals.append((stage.path, final))
        return stage.path

    def final(self, staged: str | Path) -> Path:
        """Where a staged path ends up after :meth:`commit`."""
        s = Path(staged)
        for st, fin in sorted(self._finals, key=lambda x: -len(str(x[0]))):
            if s == st or st in s.parents:
                return fin / s.relative_to(st)
        return s

    def commit(self) -> None:
        problems = [c for st in self._stages.values() for c in st._conflicts()]
        if problems:
            self.abort()
            raise OutputError("; ".join(problems) + "; nothing was written")
        try:
            for st in self._stages.values():
                st.commit()
        except OSError as err:
            self.abort()
            raise OutputError(f"cannot move the outputs into place ({describe_oserror(err)})") from None
        self.done = True

    def abort(self) -> None:
        for st in self._stages.values():
            st.abort()
        self.done = True


@contextlib.contextmanager
def transaction() -> Iterator[Transaction]:
    """A :class:`Transaction` committed when the block ends normally and aborted
    (nothing at the output paths changed) when it raises::

        with outputs.transaction() as tx:
            traj.to_csv(tx.file("out/traj.csv"))
            plots.joint_figures(traj, tx.folder("out/figs"))
    """
    tx = Transaction()
    _ACTIVE.append(tx)
    try:
        try:
            yield tx
        except BaseException:
            tx.abort()
            raise
        tx.commit()
    finally:
        _ACTIVE.remove(tx)
