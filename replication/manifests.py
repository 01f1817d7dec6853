"""Output manifests: each workflow output's SHA-256 and size (a table's also its row count and
columns), recorded beside it when it is written (:func:`write_with_manifest`), and the checks
that an output still matches its manifest.

Every output a rule writes has one: the tables (:func:`replication.tables.write_table`,
:func:`replication.tables.write_json`), the figures (:func:`replication.report.figures.save_figure`)
and the report (``workflow/scripts/report.py``). Kept apart from :mod:`replication.tables` (pandas,
numpy) and from matplotlib so that the runner checks every output before a run
(:func:`replication.runner.rebuild_damaged`) without importing them.
"""

import contextlib
import hashlib
import json
from fnmatch import fnmatch
from pathlib import Path

from .errors import OutputError
from .files import atomic_write

#: The folders (relative to the working directory) holding the workflow's outputs, and the
#: name patterns of the files in each that are written with a manifest.
OUTPUT_FOLDERS = {"results": ("*.csv", "*.json"), "figures": ("*.png", "*.svg"), "report": ("*.html",)}


def manifest_path(path):
    """Where the manifest of the output at ``path`` is kept: ``.<name>.manifest.json`` beside it."""
    path = Path(path)
    return path.with_name(f".{path.name}.manifest.json")


@contextlib.contextmanager
def write_with_manifest(path, **fields):
    """Write an output atomically (:func:`replication.files.atomic_write`), then its manifest.

    Parameters
    ----------
    path : str or Path
        The output; its folder is created if missing.
    **fields
        Recorded in the manifest beside ``bytes`` and ``sha256`` (a table's ``rows`` and
        ``columns``, a figure's ``format``); JSON-serialisable.

    Yields
    ------
    pathlib.Path
        The temporary file to write by name (``fig.savefig(tmp)``, ``tmp.write_text(...)``).

    Notes
    -----
    The digest is taken of the temporary file just before it replaces ``path``, and the
    manifest (``.<name>.manifest.json``, :func:`manifest_path`) is written after it: a crash in
    between leaves a new output beside the old manifest, which does not match, so the output
    is rebuilt (never an old output beside a manifest that says it is new).
    """
    with atomic_write(path) as tmp:
        yield tmp
        data = Path(tmp).read_bytes()
    manifest = {**fields, "bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}
    with atomic_write(manifest_path(path)) as tmp:
        Path(tmp).write_text(json.dumps(manifest) + "\n")


def file_problem(path, require_manifest=True, data=None):
    """Why the output at ``path`` cannot be trusted, or None when it matches its manifest.

    Parameters
    ----------
    path : str or Path
    require_manifest : bool
        With False an output without a manifest (written by an older revision) is accepted; a
        manifest that does not match never is.
    data : bytes, optional
        The file's content, already read (the bytes checked are then exactly those the caller
        uses); read from ``path`` when None.

    Returns
    -------
    str or None
        A phrase: ``"missing"``, ``"no manifest ..."``, ``"its manifest is unreadable"`` or
        ``"content differs from its manifest (expected ...; got ...)"``.
    """
    path = Path(path)
    if data is None:
        if not path.is_file():
            return "missing"
        data = path.read_bytes()
    try:
        manifest = json.loads(manifest_path(path).read_text())
    except FileNotFoundError:
        return "no manifest (not written by this workflow's writer)" if require_manifest else None
    except (json.JSONDecodeError, UnicodeDecodeError):
        return "its manifest is unreadable"
    if not isinstance(manifest, dict):
        return "its manifest is unreadable"
    digest = hashlib.sha256(data).hexdigest()
    if digest != manifest.get("sha256"):
        expected = [f"{manifest['rows']} rows"] if "rows" in manifest else []
        expected += [f"{manifest['bytes']} bytes"] if "bytes" in manifest else []
        expected.append(f"sha256 {str(manifest.get('sha256'))[:12]}")
        return (f"content differs from its manifest (expected {', '.join(expected)}; "
                f"got {len(data)} bytes, sha256 {digest[:12]})")
    return None


def table_problem(path, require_manifest=True):
    """Why the table at ``path`` cannot be trusted, or None (:func:`file_problem` of a table)."""
    return file_problem(path, require_manifest)


def read_verified(path, kind="output", require_manifest=True):
    """The bytes of an output after verifying exactly them against its manifest.

    Parameters
    ----------
    path : str or Path
    kind : str
        What the output is (``"figure"``, ``"report"``): the first word of the error.
    require_manifest : bool
        See :func:`file_problem`.

    Returns
    -------
    bytes

    Raises
    ------
    OutputError
        One line naming the file: missing or damaged, and to rerun ``replicate``.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        problem = "missing"
    else:
        problem = file_problem(path, require_manifest, data=data)
    if problem:
        raise OutputError(f"{kind} {path}: {problem}; rerun `replicate` to rebuild it")
    return data


def damaged_outputs(workdir, patterns=None):
    """Outputs under ``workdir``'s results/, figures/ and report/ that do not match their manifests.

    Parameters
    ----------
    workdir : str or Path
        The working directory of the workflow.
    patterns : sequence of str, optional
        Glob patterns relative to ``workdir`` (:func:`replication.runner.workflow_outputs`): only
        files matching one are checked. Default: every file of :data:`OUTPUT_FOLDERS`.

    Returns
    -------
    list of (pathlib.Path, str)
        (path, why) pairs, sorted by path. Hidden files (manifests, temporaries) are never outputs.
    """
    workdir = Path(workdir)
    out = []
    for folder, names in OUTPUT_FOLDERS.items():
        for path in {p for name in names for p in (workdir / folder).rglob(name)}:
            if not path.is_file() or path.name.startswith("."):
                continue
            rel = path.relative_to(workdir).as_posix()
            if patterns is not None and not any(fnmatch(rel, pat) for pat in patterns):
                continue
            problem = file_problem(path)
            if problem:
                out.append((path, problem))
    return sorted(out)


def remove_output(path):
    """Delete an output and its manifest (so that the workflow rebuilds it)."""
    Path(path).unlink(missing_ok=True)
    manifest_path(path).unlink(missing_ok=True)
