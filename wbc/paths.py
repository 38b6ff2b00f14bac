"""Where the data folders (``tasks/``, ``robots/``, ``scenarios/``) live.

From a clone (editable install) they sit at the repository root, next to the
``wbc`` package; in an installed wheel they are shipped inside the package as
``wbc/_data/<name>``. Both are searched, wheel layout first.
"""

from __future__ import annotations

from pathlib import Path

from wbc.errors import ConfigError

PACKAGE_DIR = Path(__file__).resolve().parent
DATA_KINDS = ("tasks", "robots", "scenarios")


def data_dir(kind: str) -> Path:
    """Folder of one data kind: ``"tasks"``, ``"robots"`` or ``"scenarios"``."""
    if kind not in DATA_KINDS:
        raise ValueError(f"unknown data kind {kind!r}; valid: {DATA_KINDS}")
    for candidate in (PACKAGE_DIR / "_data" / kind, PACKAGE_DIR.parent / kind):
        if candidate.is_dir():
            return candidate
    raise ConfigError(f"data folder '{kind}' not found next to the wbc package ({PACKAGE_DIR})")


def available(kind: str) -> list[str]:
    """Names (file stems) of the YAML files of one data kind."""
    return sorted(p.stem for p in data_dir(kind).glob("*.yaml"))


def resolve(kind: str, name_or_path: str | Path) -> Path:
    """Resolve a data file given by name (``"talos"``) or by path.

    Raises:
        ConfigError: no such file; the message lists the names available.
    """
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") and path.is_file():
        return path
    candidate = data_dir(kind) / f"{path.stem if path.suffix else path}.yaml"
    if candidate.is_file():
        return candidate
    raise ConfigError(f"no {kind[:-1]} file '{name_or_path}'", choices=available(kind))
