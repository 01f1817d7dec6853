"""Table manifests: each results table's SHA-256, row count and columns, recorded beside it by
:func:`replication.tables.write_table`, and the checks that a table still matches its manifest.

Kept apart from :mod:`replication.tables` (pandas, numpy) so that the runner checks every table
before a run (:func:`replication.runner.rebuild_damaged`) without importing them.
"""

import hashlib
import json
from pathlib import Path


def manifest_path(path):
    """Where the manifest of the table at ``path`` is kept: ``.<name>.manifest.json`` beside it."""
    path = Path(path)
    return path.with_name(f".{path.name}.manifest.json")


def table_problem(path, require_manifest=True):
    """Why the table at ``path`` cannot be trusted, or None when it matches its manifest.

    :func:`write_table` records each table's row count, columns and SHA-256 in a manifest
    beside it; a table truncated, overwritten or edited since then no longer matches. With
    ``require_manifest=False`` a table without a manifest (written by an older revision)
    is accepted; a manifest that does not match never is.
    """
    path = Path(path)
    if not path.is_file():
        return "missing"
    mpath = manifest_path(path)
    try:
        manifest = json.loads(mpath.read_text())
    except FileNotFoundError:
        return "no manifest (not written by this workflow's writer)" if require_manifest else None
    except (json.JSONDecodeError, UnicodeDecodeError):
        return "its manifest is unreadable"
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    if digest != manifest.get("sha256"):
        return f"content differs from its manifest ({manifest.get('rows')} rows, sha256 {str(manifest.get('sha256'))[:12]})"
    return None


def damaged_tables(results):
    """Tables (CSV and JSON records) under the ``results`` folder that do not match their manifests:
    (path, why) pairs."""
    out = []
    for path in sorted(list(Path(results).rglob("*.csv")) + list(Path(results).rglob("[!.]*.json"))):
        problem = table_problem(path)
        if problem:
            out.append((path, problem))
    return out


def remove_table(path):
    """Delete a table and its manifest (so that the workflow rebuilds it)."""
    Path(path).unlink(missing_ok=True)
    manifest_path(path).unlink(missing_ok=True)
