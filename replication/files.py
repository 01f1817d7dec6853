"""The one atomic file writer: every table, figure and report is written through it.

A file is written to a temporary name in its own folder and renamed over the target
only when complete, so a crash or an interrupt mid-write leaves either the old file
or none, never a partial one (``replicate`` resumes interrupted runs on that basis).
"""

import contextlib
import os
import tempfile
from pathlib import Path


@contextlib.contextmanager
def atomic_write(path):
    """Context manager yielding a temporary path to write; on success it replaces ``path``.

    Parameters
    ----------
    path : str or Path
        The target; its folder is created if missing.

    Yields
    ------
    pathlib.Path
        A fresh file in the target's folder (``.<name>.<random>.tmp``). Write it by name
        (``fig.savefig(tmp)``, ``tmp.write_text(...)``, ``open(tmp, "w")``).

    Notes
    -----
    The temporary file gets the permissions of a newly created file (0666 minus the
    umask), not :func:`tempfile.mkstemp`'s 0600. On any exception it is removed and
    the target is left untouched.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
