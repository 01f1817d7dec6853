# Helpers shared by the rules. The configuration is validated once, here.
import ast
import hashlib
import json
import os
from functools import lru_cache
from pathlib import Path

from replication.config import validate_config
from replication.errors import ConfigError

try:
    _validated = validate_config(dict(config))
except ConfigError as exc:
    raise WorkflowError(str(exc))
config.clear()
config.update(_validated)

BASE = Path(workflow.basedir)
PKG = BASE / "replication"
SCRIPTS = BASE / "workflow" / "scripts"
REGISTRY = str(PKG / "registry.yaml")


def _module_file(name):
    """The file of module ``name`` ("replication.model.plant") inside PKG, or None."""
    parts = name.split(".")
    if parts[0] != "replication":
        return None
    path = PKG.joinpath(*parts[1:])
    if (path / "__init__.py").is_file():
        return path / "__init__.py"
    if path.with_suffix(".py").is_file():
        return path.with_suffix(".py")
    return None


@lru_cache(maxsize=None)
def _tree(path):
    """The parsed module at ``path`` (each file parsed once per workflow load)."""
    return ast.parse(path.read_text(), filename=str(path))


@lru_cache(maxsize=None)
def _imported_modules(path, name):
    """Modules a file imports anywhere in its body (lazy imports included), as absolute names."""
    tree = _tree(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                modname = ".".join(base + ([node.module] if node.module else []))
            else:
                modname = node.module or ""
            found.append(modname)
            found += [f"{modname}.{a.name}" for a in node.names]  # "from . import paper" imports a module
    return tuple(found)


@lru_cache(maxsize=None)
def _package_entries():
    """Relative paths (normalised, "/"-separated) of every file and folder inside PKG."""
    out = set()
    for root, dirs, files in os.walk(PKG, followlinks=True):
        dirs[:] = [d for d in dirs if d != "__pycache__"]
        rel = os.path.relpath(root, PKG)
        for name in dirs + files:
            out.add(os.path.normpath(os.path.join(rel, name)).replace(os.sep, "/"))
    return frozenset(out)


def _relative(root, value):
    """``root / value`` relative to PKG, normalised without touching the disk."""
    joined = value if os.path.isabs(value) else os.path.join(root, value)
    return os.path.normpath(os.path.relpath(joined, PKG)).replace(os.sep, "/")


@lru_cache(maxsize=None)
def _data_files(path):
    """Package data a module reads: string literals naming a data file or a data folder (one
    without Python modules, e.g. ``templates``) beside the module or at the package root."""
    out = []
    for node in ast.walk(_tree(path)):
        if not (isinstance(node, ast.Constant) and isinstance(node.value, str)) or not node.value.strip() \
                or len(node.value) > 200 or "\n" in node.value:
            continue
        for root in (path.parent, PKG):
            if _relative(root, node.value) not in _package_entries():
                continue                                # cheap filter: names no file or folder of PKG
            target = (root / node.value).resolve()
            if target == root.resolve() or PKG.resolve() not in target.parents:
                continue
            if target.is_file() and target.suffix != ".py":
                out.append(target)
            elif target.is_dir() and not any(target.rglob("*.py")):
                out += [f for f in sorted(target.rglob("*")) if f.is_file()]
    return tuple(out)


def _code_inputs(script):
    """Code inputs of one script, computed from the sources (see :func:`code_inputs`)."""
    seen, todo = {}, [(SCRIPTS / f"{script}.py", "__script__")]
    while todo:
        path, name = todo.pop()
        for modname in _imported_modules(path, name):
            parts = modname.split(".")
            for i in range(1, len(parts) + 1):       # a module's parent packages run first
                sub = ".".join(parts[:i])
                f = _module_file(sub)
                if f is not None and sub not in seen:
                    seen[sub] = f
                    todo.append((f, sub))
    files = set(seen.values()) | {SCRIPTS / f"{script}.py"}
    for f in list(files):
        files.update(_data_files(f))
    return sorted(str(f) for f in files)


CODE_INPUTS_CACHE = Path(".snakemake") / "replication" / "code_inputs.json"


def _sources_key():
    """SHA-256 of everything the code inputs depend on: this file (the algorithm), where the package
    is, the name of every file and folder in the package and the scripts folder, and the text of
    every Python file (a name that is not a readable regular file, e.g. an editor's dangling lock
    link, counts by its name alone)."""
    h = hashlib.sha256(str(BASE.resolve()).encode())
    h.update(Path(workflow.basedir, "workflow", "rules", "common.smk").read_bytes())
    for root in (PKG, SCRIPTS):
        for dirpath, dirs, files in os.walk(root, followlinks=True):
            dirs[:] = sorted(d for d in dirs if d != "__pycache__")
            for f in sorted(files):
                path = os.path.join(dirpath, f)
                h.update(b"\0" + path.encode() + b"\0")
                if f.endswith(".py") and os.path.isfile(path):
                    try:
                        with open(path, "rb") as fh:
                            h.update(fh.read())
                    except OSError:
                        h.update(b"\0unreadable\0")
    return h.hexdigest()


@lru_cache(maxsize=None)
def _all_code_inputs():
    """{script: code inputs} of every workflow script, from the cache in ``.snakemake/replication/``
    when its key (:func:`_sources_key`) matches the sources, else computed and stored there. The key
    covers every input of the computation, so a stale entry is never used."""
    key = _sources_key()
    try:
        cached = json.loads(CODE_INPUTS_CACHE.read_text())
        if cached.get("key") == key and isinstance(cached.get("inputs"), dict):
            return cached["inputs"]
    except (OSError, ValueError, AttributeError):
        pass
    inputs = {p.stem: _code_inputs(p.stem) for p in sorted(SCRIPTS.glob("*.py"))}
    try:
        CODE_INPUTS_CACHE.parent.mkdir(parents=True, exist_ok=True)
        tmp = CODE_INPUTS_CACHE.with_name(f".{CODE_INPUTS_CACHE.name}.{os.getpid()}.tmp")
        tmp.write_text(json.dumps({"key": key, "inputs": inputs}))
        os.replace(tmp, CODE_INPUTS_CACHE)
    except OSError:
        pass                                          # a read-only folder: no cache, same inputs
    return inputs


def code_inputs(script):
    """Code inputs of the rule that runs ``workflow/scripts/<script>.py``.

    The script itself and its import closure inside the package (found with ``ast``, lazy
    imports included, each package's ``__init__`` with its modules), plus the
    data files those modules read (registry, schema, templates). Editing any of
    them reruns the rule; editing anything else does not. Computed once for every script and
    kept in ``.snakemake/replication/code_inputs.json`` under a hash of the sources.
    """
    inputs = _all_code_inputs()
    if script not in inputs:
        raise WorkflowError(f"code_inputs: no script workflow/scripts/{script}.py")
    return list(inputs[script])
