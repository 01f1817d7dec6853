# Helpers shared by the rules. The configuration is validated once, here.
import ast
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
    for root, dirs, files in os.walk(PKG):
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


def code_inputs(script):
    """Code inputs of the rule that runs ``workflow/scripts/<script>.py``.

    The script itself and its import closure inside the package (found with ``ast``, lazy
    imports included, each package's ``__init__`` with its modules), plus the
    data files those modules read (registry, schema, templates). Editing any of
    them reruns the rule; editing anything else does not.
    """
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
