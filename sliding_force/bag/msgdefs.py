"""ROS 2 message definitions and classes, looked up through the ament index.

``message_definition("sensor_msgs/msg/JointState")`` returns the text rosbag2 stores as the
MCAP schema of a topic (schema encoding ``ros2msg``): the type's own ``.msg`` file, followed by
every nested type it uses, depth first and each only once, each one introduced by a line of 80
``=`` and a ``MSG: pkg/Type`` line. Dependencies are taken, as rosbag2 does, from the field
types of each ``.msg`` file in sorted order; names keep the spelling of the referring file
(``std_msgs/Header``), unqualified names get the package of the referring file.
"""

from __future__ import annotations

import functools
import importlib
import json
import re
from pathlib import Path
from typing import Any

__all__ = [
    "SCHEMA_ENCODING_IDL",
    "SCHEMA_ENCODING_MSG",
    "UnknownMessageTypeError",
    "message_class",
    "message_definition",
    "normalize_type_name",
    "schema_for",
    "type_description_hash",
]

SCHEMA_ENCODING_MSG = "ros2msg"
SCHEMA_ENCODING_IDL = "ros2idl"

_SEPARATOR = "=" * 80 + "\n"
_MAX_DEPTH = 50  # the recursion limit rosbag2 uses as well
_NAME = r"[a-zA-Z][a-zA-Z0-9_]*"
_TYPE_NAME = re.compile(rf"^({_NAME})/(?:({_NAME})/)?({_NAME})$")
# A field (or constant) line of a .msg file: "<type>[<bound>] <name>..." at the start of a line.
_MSG_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_IDL_INCLUDE = re.compile(r'(?:^|\n)#include\s+(?:"|<)([a-zA-Z0-9_/]+)\.idl(?:"|>)')
_PRIMITIVES = frozenset(
    ("bool", "byte", "char", "float32", "float64", "string")
    + tuple(f"{sign}int{bits}" for sign in ("", "u") for bits in (8, 16, 32, 64))
)


class UnknownMessageTypeError(LookupError):
    """A message type name is malformed or its package/files/module cannot be found."""


def _split(type_name: str) -> tuple[str, str, str]:
    """Split ``pkg/msg/Type`` or ``pkg/Type`` into (package, namespace, type)."""
    match = _TYPE_NAME.match(type_name)
    if match is None:
        raise UnknownMessageTypeError(
            f"message type name {type_name!r} is not of the form 'pkg/msg/Type' or 'pkg/Type'"
        )
    package, namespace, name = match.groups()
    return package, namespace or "msg", name


def normalize_type_name(type_name: str) -> str:
    """Return the canonical ``pkg/msg/Type`` spelling of ``pkg/Type`` or ``pkg/msg/Type``."""
    package, namespace, name = _split(type_name)
    return f"{package}/{namespace}/{name}"


@functools.cache
def _share_dir(package: str) -> Path:
    from ament_index_python.packages import PackageNotFoundError, get_package_share_directory

    try:
        return Path(get_package_share_directory(package))
    except (PackageNotFoundError, LookupError, ValueError) as err:
        raise UnknownMessageTypeError(
            f"package {package!r} is not in the ament index ({err}); is AMENT_PREFIX_PATH set?"
        ) from None


class _MissingFileError(Exception):
    pass


@functools.cache
def _interface_file(type_name: str, extension: str) -> str:
    """Text of share/<pkg>/<ns>/<Type><extension>; raises _MissingFileError if absent."""
    package, namespace, name = _split(type_name)
    path = _share_dir(package) / namespace / f"{name}{extension}"
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise _MissingFileError(str(path)) from None


def _dependencies(text: str, package: str, extension: str) -> list[str]:
    if extension == ".idl":
        return sorted(set(_IDL_INCLUDE.findall(text)))
    deps: set[str] = set()
    for field_type in _MSG_FIELD_TYPE.findall(text):
        if field_type in _PRIMITIVES:
            continue
        deps.add(field_type if "/" in field_type else f"{package}/{field_type}")
    return sorted(deps)


def _concatenated(root: str, extension: str) -> str:
    marker = "MSG: " if extension == ".msg" else "IDL: "
    seen: set[str] = set()

    def expand(type_name: str, depth: int) -> str:
        if depth <= 0:
            raise UnknownMessageTypeError(f"{root}: nested types deeper than {_MAX_DEPTH} levels")
        text = _interface_file(type_name, extension)
        parts = [text]
        for dep in _dependencies(text, _split(type_name)[0], extension):
            if dep not in seen:
                seen.add(dep)
                parts += ["\n", _SEPARATOR, marker, dep, "\n", expand(dep, depth - 1)]
        return "".join(parts)

    return expand(root, _MAX_DEPTH)


@functools.cache
def message_definition(type_name: str) -> str:
    """Full ``ros2msg`` definition of ``type_name`` (e.g. "sensor_msgs/msg/JointState").

    Raises UnknownMessageTypeError if the type or one of its nested types has no .msg file.
    """
    try:
        return _concatenated(type_name, ".msg")
    except _MissingFileError as missing:
        raise UnknownMessageTypeError(f"{type_name}: no .msg file {missing}") from None


@functools.cache
def schema_for(type_name: str) -> tuple[str, str]:
    """(schema encoding, schema text) as rosbag2 stores them, falling back to IDL like rosbag2.

    Returns ("ros2msg", message_definition(type_name)) when all .msg files exist, otherwise
    ("ros2idl", concatenated .idl files with an "IDL: <type>" header).
    """
    try:
        return SCHEMA_ENCODING_MSG, message_definition(type_name)
    except UnknownMessageTypeError:
        try:
            body = _concatenated(type_name, ".idl")
        except _MissingFileError as missing:
            raise UnknownMessageTypeError(f"{type_name}: no .msg or .idl file {missing}") from None
        return SCHEMA_ENCODING_IDL, f"{_SEPARATOR}IDL: {type_name}\n{body}"


@functools.cache
def message_class(type_name: str) -> type[Any]:
    """Python message class of ``type_name`` ("pkg/msg/Type" or "pkg/Type")."""
    package, namespace, name = _split(type_name)
    try:
        module = importlib.import_module(f"{package}.{namespace}")
        cls = getattr(module, name)
    except (ImportError, AttributeError) as err:
        raise UnknownMessageTypeError(f"cannot import message type {type_name!r}: {err}") from None
    if not isinstance(cls, type):
        raise UnknownMessageTypeError(f"{package}.{namespace}.{name} is not a message class")
    return cls


@functools.cache
def type_description_hash(type_name: str) -> str:
    """REP-2011 type hash ("RIHS01_<sha256 hex>") from share/<pkg>/msg/<Type>.json, or ""."""
    canonical = normalize_type_name(type_name)
    try:
        data = json.loads(_interface_file(canonical, ".json"))
    except (_MissingFileError, UnknownMessageTypeError, ValueError):
        return ""
    for entry in data.get("type_hashes", []):
        if entry.get("type_name") == canonical:
            return str(entry.get("hash_string", ""))
    return ""
