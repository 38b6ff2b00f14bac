"""Locating the ``example-robot-data`` files (URDF, SRDF, meshes).

``example-robot-data`` ships its files under ``<site-packages>/cmeel.prefix/share``
and no Python loader. Pinocchio and placo resolve ``package://`` URIs through
``ROS_PACKAGE_PATH``; :func:`package_dirs` returns what to pass them, and
:func:`resolve_package_uri` turns a URI into a file path (for MuJoCo).
"""

from __future__ import annotations

import os
import sysconfig
from functools import cache
from pathlib import Path

from wbc.errors import ConfigError


@cache
def share_dir() -> Path:
    """The ``cmeel.prefix/share`` folder that holds ``example-robot-data``."""
    candidates = [Path(sysconfig.get_paths()["purelib"]), Path(sysconfig.get_paths()["platlib"])]
    try:
        import pinocchio

        candidates.append(Path(pinocchio.__file__).resolve().parents[4])
    except ImportError:  # pragma: no cover - pin is a hard dependency
        pass
    for site in candidates:
        share = site / "cmeel.prefix" / "share"
        if (share / "example-robot-data" / "robots").is_dir():
            return share
    raise ConfigError(
        "example-robot-data not found (looked under "
        + ", ".join(str(c) for c in candidates)
        + "); install it with: pip install example-robot-data"
    )


def robots_dir() -> Path:
    """``.../share/example-robot-data/robots``."""
    return share_dir() / "example-robot-data" / "robots"


def package_dirs() -> list[str]:
    """Folders in which ``package://`` URIs resolve; also exported to ``ROS_PACKAGE_PATH``."""
    share = str(share_dir())
    current = os.environ.get("ROS_PACKAGE_PATH", "")
    if share not in current.split(os.pathsep):
        os.environ["ROS_PACKAGE_PATH"] = share + (os.pathsep + current if current else "")
    return [share]


def resolve_asset(path: str, *, file: str | None = None, key: str | None = None) -> Path:
    """A robot file given relative to ``example-robot-data/robots`` or as an absolute path.

    ``file`` and ``key`` (the robot file and its key naming ``path``) go into the error.
    """
    p = Path(path)
    full = p if p.is_absolute() else robots_dir() / p
    if not full.is_file():
        raise ConfigError(f"robot file not found: {full}", file=file, key=key)
    return full


def resolve_package_uri(uri: str) -> Path:
    """Turn ``package://pkg/sub/file.stl`` into a path under :func:`share_dir`."""
    prefix = "package://"
    if uri.startswith(prefix):
        return share_dir() / uri[len(prefix) :]
    return Path(uri)
