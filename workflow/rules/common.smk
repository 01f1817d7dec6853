# Helpers shared by the rules. The configuration is validated once, here.
from pathlib import Path

from replication.config import validate_config
from replication.errors import ConfigError

try:
    _validated = validate_config(dict(config))
except ConfigError as exc:
    raise WorkflowError(str(exc))
config.clear()
config.update(_validated)

PKG = Path(workflow.basedir) / "replication"
REGISTRY = str(PKG / "registry.yaml")


def pkg(*modules):
    """Package files a rule depends on, so that editing them reruns the rule."""
    return [str(PKG / m) for m in modules]


CORE = pkg("__init__.py", "errors.py", "registry.py", "readings.py", "tables.py", "config.py",
           "stages/__init__.py", "stages/paper.py", "beam.py", "plant.py")
