"""Output files that are never lost or left half written.

A file is written beside its target under a temporary name (`<stem>.partial-
<random><suffix>`: rerun still opens a recording by that name) and moved into
place, an atomic rename on the same filesystem, only once it is whole: a run
that fails leaves whatever was at the target as it was, and no partial file
behind. (A run killed outright, by SIGKILL or a power cut, leaves its
partial file.) Paths are checked before a run starts, so that a bad one costs
nothing.
"""

import os
import shutil
import tempfile
from pathlib import Path


UMASK = os.umask(0o022)  # read once: the only way to learn it is to set it
os.umask(UMASK)


class OutputError(OSError):
    """An output file that cannot be written; the message says which and why."""


def check_target(path, what):
    """Check that `path` can be written (not a directory; its folder there or
    creatable, and writable) without writing anything. Raises OutputError
    naming `what`."""
    path = Path(path)
    if path.is_dir():
        raise OutputError(f"{what} {path} is a directory; give a file name")
    folder = existing_parent(path)
    if not folder.is_dir():
        raise OutputError(f"{what} {path}: {folder} is not a directory")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f"{what} {path}: cannot write in {folder}")
    if path.exists() and not os.access(path, os.W_OK):
        raise OutputError(f"{what} {path}: the file exists and cannot be overwritten")
    try:  # permissions can say yes where the filesystem says no (/proc, a read-only mount): ask it
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as error:
        raise OutputError(f"{what} {path}: cannot write in {folder} ({error.strerror or error})") from None


def existing_parent(path):
    """The nearest folder above `path` that exists."""
    folder = Path(path).absolute().parent
    while not folder.exists():
        folder = folder.parent
    return folder


def free_bytes(path):
    """Free space on the filesystem that would hold `path`."""
    return shutil.disk_usage(existing_parent(path)).free


class Partial:
    """A file being written beside `target` (created now, empty): `commit()`
    moves it into place, `discard()` removes it. Either leaves no temporary
    file behind."""

    def __init__(self, target, what="output"):
        self.target = Path(target)
        check_target(self.target, what)
        try:
            self.target.parent.mkdir(parents=True, exist_ok=True)
            fd, name = tempfile.mkstemp(
                prefix=f"{self.target.stem}.partial-", suffix=self.target.suffix, dir=self.target.parent
            )
        except OSError as error:
            raise OutputError(f"{what} {self.target}: {error.strerror or error}") from None
        os.close(fd)
        self.path = Path(name)
        os.chmod(self.path, 0o666 & ~UMASK)  # mkstemp's file is private; the target gets the usual rights

    def size(self):
        return self.path.stat().st_size if self.path.exists() else 0

    def commit(self):
        os.replace(self.path, self.target)

    def discard(self):
        self.path.unlink(missing_ok=True)


def write_text(target, text, what="output"):
    """Write `text` to `target` whole or not at all."""
    partial = Partial(target, what)
    try:
        partial.path.write_text(text)
    except OSError as error:
        partial.discard()
        raise OutputError(f"{what} {target}: {error.strerror or error}") from None
    partial.commit()
