"""The report's output folder: everything is written into a fresh staging
folder beside it and moved into place only when complete, so a failed report
(a full disk, an error while drawing) leaves no partial folder and no partial
file in an existing one."""
import os
import shutil
import tempfile

from .io import ReportInputError


class ReportWriteError(Exception):
    """Writing the figures failed (not the user's input): the command line prints it and exits 1."""


def os_error_in(e):
    """The OSError that `e` is or arose from (matplotlib's PDF writer, failing to write,
    raises an AttributeError while cleaning up); None for other errors."""
    seen = set()
    while e is not None and id(e) not in seen:
        if isinstance(e, OSError):
            return e
        seen.add(id(e))
        e = e.__cause__ or e.__context__
    return None


class Staging:
    """`with Staging(out) as tmp:` the figures go to tmp; on success they are moved to out
    (created when missing, files of the same name replaced); on any failure tmp and the
    folders made for it are removed."""

    def __init__(self, out):
        self.out = out
        if os.path.exists(out) and not os.path.isdir(out):
            raise ReportInputError(f"--out: '{out}' is a file; allowed: a directory (made when missing)")
        parent = os.path.dirname(os.path.abspath(out))
        self.made = []  # parents that did not exist, outermost last
        p = parent
        while not os.path.exists(p):
            self.made.append(p)
            p = os.path.dirname(p)
        if not os.path.isdir(p):
            raise ReportInputError(f"--out: '{p}' is not a directory; allowed: a directory (made when missing)")
        try:
            os.makedirs(parent, exist_ok=True)
            self.tmp = tempfile.mkdtemp(prefix=f".{os.path.basename(os.path.abspath(out))}.tmp-", dir=parent)
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(self.tmp, 0o777 & ~umask)  # mkdtemp's 0700 would become the folder's mode
        except OSError as e:
            self._remove_parents()
            raise ReportInputError(f"--out: cannot write into '{out}': {e.strerror}; "
                                   "allowed: a directory that can be written") from None

    def __enter__(self):
        return self.tmp

    def __exit__(self, kind, value, tb):
        if kind is None:
            try:
                self._publish()
                return False
            except OSError as e:
                kind, value = type(e), e
        shutil.rmtree(self.tmp, ignore_errors=True)
        self._remove_parents()
        value = os_error_in(value)
        if value is not None:
            where = os.path.join(self.out, os.path.basename(value.filename)) if value.filename else self.out
            raise ReportWriteError(f"cannot write '{where}': {value.strerror}") from None
        return False

    def _publish(self):
        if not os.path.exists(self.out):
            os.rename(self.tmp, self.out)
            return
        for name in os.listdir(self.tmp):  # same file system: each move is atomic and needs no space
            os.replace(os.path.join(self.tmp, name), os.path.join(self.out, name))
        os.rmdir(self.tmp)

    def _remove_parents(self):
        for p in self.made:
            try:
                os.rmdir(p)
            except OSError:
                break
