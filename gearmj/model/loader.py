"""Read TOML model files into :class:`~gearmj.model.schema.GearPair` (SI), with ``--set`` overrides.

One generic reader walks the dataclass fields of the schema: each field's metadata says whether it
is a quantity of some dimension (parsed by :func:`gearmj.units.to_si`), an integer, a choice, a
tuple or a nested table. Unknown keys are errors with a "did you mean".
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import re
import tomllib
from pathlib import Path
from typing import Any

from gearmj.errors import ModelError, shown
from gearmj.files import read_text
from gearmj.model.schema import GearPair
from gearmj.units import to_si

#: largest integer accepted for an integer key before its own range check (beyond it floats lose integers)
MAX_INTEGER = 2**53


def load_model(path: str | Path, overrides: list[str] | tuple[str, ...] = ()) -> GearPair:
    """Load and validate a model file; ``overrides`` are ``key=value`` strings (TOML dotted keys).

    Raises :class:`ModelError` for a missing file, bad TOML, unknown keys, wrong units or values
    outside their physical range. A gear's missing ``mass`` and ``polar_inertia`` come from its blank
    (:mod:`gearmj.model.blank`).
    """
    path = Path(path)
    raw = read_toml(path, overrides)
    if is_train(raw):
        raise ModelError(f"{str(path)!r} is a gear-train file: this command takes one gear pair (a pair file).")
    return pair_from_dict(raw, path)


def pair_from_dict(raw: dict[str, Any], source: Path | None) -> GearPair:
    """A validated :class:`GearPair` from the dict of a pair file (missing mass and inertia from the blank)."""
    from gearmj.model.blank import with_blank_inertia
    from gearmj.model.validate import validate_model

    model = model_from_dict(raw, source=source)
    validate_model(model)
    return with_blank_inertia(model)


#: keys that only a train file has
TRAIN_KEYS = ("shaft", "drive", "load", "bearing", "coupling", "planetary")


def is_train(raw: dict[str, Any]) -> bool:
    """True for the dict of a gear-train file (it has shafts, a drive, loads, bearings or couplings)."""
    if "stage" in raw:
        raise ModelError("[[stage]] tables: the two-stage drivetrain format was replaced by gear-train files "
                         "([gear.<name>], [shaft.<name>], [mesh.<name>], ...; see docs/gear-trains.md).")
    return any(key in raw for key in TRAIN_KEYS)


def load_train(path: str | Path, overrides: list[str] | tuple[str, ...] = ()):
    """Load a gear-train file, or a pair file as the one-mesh train, into a :class:`gearmj.model.train.GearTrain`.

    ``overrides`` are ``key=value`` strings (``mesh.stage2.friction.mu=0.1``; in a pair file the pair keys).
    """
    path = Path(path)
    return train_from_dict(read_toml(path, overrides), path)


def train_from_dict(raw: dict[str, Any], source: Path | None = None):
    """A validated :class:`gearmj.model.train.GearTrain` from the dict of a train file, or of a pair file as the
    one-mesh train (``raw`` is changed: the train-wide defaults are merged into its meshes)."""
    from gearmj.model.resolve import resolve_train
    from gearmj.model.train import train_from_pair
    from gearmj.model.train_schema import MESH_SETTINGS, TrainFile

    if not is_train(raw):
        return train_from_pair(pair_from_dict(raw, source))
    for key in ("pinion", "pair", "housing"):
        if key in raw:
            raise ModelError(f"[{key}] is a pair-file table; a train file has [gear.<name>], [shaft.<name>], "
                             "[bearing.<name>], [mesh.<name>], [drive] and [load.<name>] tables.")
    defaults = {f.name: f.metadata["table"] for f in dataclasses.fields(TrainFile) if f.name in MESH_SETTINGS}
    for key, cls in defaults.items():  # the train-level defaults, checked under their own names
        read_dataclass(cls, raw.get(key, {}), prefix=f"{key}.")
    for kind in ("mesh", "planetary"):  # a planetary set's damping also holds its bearings' (bearing_ratio)
        parts = raw.get(kind, {})
        for part in parts.values() if isinstance(parts, dict) else ():
            for key in MESH_SETTINGS:
                own = part.get(key, {}) if isinstance(part, dict) else None
                if isinstance(own, dict) and (key in raw or key in part):
                    base = {k: v for k, v in raw.get(key, {}).items()
                            if not (kind == "mesh" and key == "damping" and k == "bearing_ratio")}
                    part[key] = base | own
    file = dataclasses.replace(read_dataclass(TrainFile, raw), source=source)
    return resolve_train(file)


def read_toml(path: str | Path, overrides: list[str] | tuple[str, ...] = (), kind: str = "model") -> dict[str, Any]:
    """Read a TOML file into a dict and apply ``key=value`` overrides; ``kind`` names the file in errors."""
    raw = parse_toml(read_text(path, f"{kind} file"), f"{kind} file {str(path)!r}")
    for item in overrides:
        apply_override(raw, item)
    return raw


def parse_toml(text: str, where: str) -> dict[str, Any]:
    """The TOML document ``text``; ``where`` names it in the error (tomllib also raises ValueError, e.g. for
    an integer of more than 4300 digits)."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ModelError(f"{where} is not valid TOML: {exc}.") from None
    except ValueError as exc:
        raise ModelError(f"{where} holds a value TOML cannot read ({str(exc).split(';')[0]}).") from None


def model_from_dict(raw: dict[str, Any], source: Path | None = None) -> GearPair:
    """Build a :class:`GearPair` from a plain dict (as read from TOML); no physical validation."""
    model = _read_table(GearPair, raw, prefix="")
    return dataclasses.replace(model, source=source)


def apply_override(raw: dict[str, Any], item: str) -> None:
    """Apply one ``key=value`` override in place; the value is read as TOML, else as a string."""
    if "=" not in item:
        raise ModelError(f"--set {item!r} is not of the form key=value (e.g. operating.torque=\"800 lbf*in\").")
    key, text = (part.strip() for part in item.split("=", 1))
    try:
        value = tomllib.loads(f"v = {text}")["v"]
    except (tomllib.TOMLDecodeError, ValueError):  # not a TOML value: a bare string
        value = text.strip("'\"")
    set_key(raw, key, value)


def set_key(raw: dict[str, Any], key: str, value: Any) -> None:
    """Set the dotted ``key`` (``operating.torque``) of a model dict in place, creating tables on the way."""
    node = raw
    parts = key.split(".")
    for part in parts[:-1]:
        node = node.setdefault(part, {})
        if not isinstance(node, dict):
            raise ModelError(f"--set {key!r}: {part!r} is a value, not a table.")
    node[parts[-1]] = value


def read_dataclass(cls: type, raw: Any, prefix: str = ""):
    """Build the schema dataclass ``cls`` from a dict (unknown keys, units and types checked, SI result)."""
    return _read_table(cls, raw, prefix)


def with_preset(cls: type, value: Any, full: str) -> Any:
    """A table of a class with ``PRESETS`` (a material): a bare name is ``{preset = name}``, and the preset's
    values fill the keys the table does not give."""
    presets = getattr(cls, "PRESETS", None)
    if presets is None:
        return value
    if isinstance(value, str):
        value = {"preset": value}
    if not isinstance(value, dict) or "preset" not in value:
        return value
    name = value["preset"]
    if not isinstance(name, str) or name not in presets:
        close = difflib.get_close_matches(str(name), list(presets), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ModelError(f"{full} = {shown(name)} is not a preset; presets: {', '.join(presets)}{hint}.")
    names = {f.name for f in dataclasses.fields(cls)}
    return {**{k: v for k, v in presets[name].items() if k in names}, **value}


def read_integer(value: Any, field: str) -> int:
    """An integer key: an int or an integral finite float, at most :data:`MAX_INTEGER` in magnitude."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ModelError(f"{field} = {shown(value)} must be an integer.")
    if isinstance(value, float) and not (math.isfinite(value) and value == int(value)):
        raise ModelError(f"{field} = {value!r} must be a finite integer.")
    if abs(value) > MAX_INTEGER:
        raise ModelError(f"{field} = {shown(value)} is out of range (integer keys are below 2^53 in magnitude).")
    return int(value)


#: a part name in a train file ([gear.<name>], [mesh.<name>], ...): also a MuJoCo body and joint prefix
PART_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")


def schema_fields(cls: type) -> dict[str, dataclasses.Field]:
    """The fields of a schema dataclass that a file may set: not internal, not in ``cls.EXCLUDED_KEYS`` (a dict
    key -> why the key does not belong there, for fields a subclass inherits but does not take)."""
    excluded = getattr(cls, "EXCLUDED_KEYS", {})
    return {f.name: f for f in dataclasses.fields(cls) if not f.metadata.get("internal") and f.name not in excluded}


def _read_table(cls: type, raw: Any, prefix: str):
    name = prefix.rstrip(".") or "model"
    if not isinstance(raw, dict):
        raise ModelError(f"{name} must be a table, got {shown(raw)}.")
    fields = schema_fields(cls)
    for key in raw:
        if key not in fields:
            if key in getattr(cls, "EXCLUDED_KEYS", {}):
                raise ModelError(f"'{prefix}{key}' is not a key here: {cls.EXCLUDED_KEYS[key]}")
            close = difflib.get_close_matches(key, list(fields), n=1)
            hint = f"; did you mean '{prefix}{close[0]}'?" if close else f"; allowed: {', '.join(sorted(fields))}."
            raise ModelError(f"unknown key {shown(prefix + str(key))}{hint}")
    kwargs = {}
    for key, f in fields.items():
        full = f"{prefix}{key}"
        meta = f.metadata
        if key not in raw:
            if meta.get("required") or (
                f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
            ):
                raise ModelError(f"{full} is missing ({meta.get('doc', 'required')}).")
            continue
        kwargs[key] = _read_value(meta, raw[key], full, str(f.type))
    return cls(**kwargs)


def _read_value(meta: dict, value: Any, full: str, annotation: str):
    if "table" in meta:
        return _read_table(meta["table"], with_preset(meta["table"], value, full), prefix=f"{full}.")
    if "tables" in meta:  # an array of tables, [[name]] in TOML
        if not isinstance(value, list):
            raise ModelError(f"{full} must be an array of tables ([[{full}]]), got {shown(value)}.")
        return tuple(_read_table(meta["tables"], item, prefix=f"{full}[{i}].") for i, item in enumerate(value))
    if "named" in meta:  # a table of named tables, [<key>.<name>] in TOML
        if not isinstance(value, dict) or not all(isinstance(item, dict) for item in value.values()):
            raise ModelError(f"{full} must hold named tables ([{full}.<name>]), got {value!r}.")
        for part in value:
            if not PART_NAME.fullmatch(part):
                raise ModelError(f"{full}.{part}: a part name must start with a letter and hold only letters, digits "
                                 "and underscores.")
        return {part: _read_table(meta["named"], item, prefix=f"{full}.{part}.") for part, item in value.items()}
    if "list" in meta:  # a list of quantities of any length
        if not isinstance(value, list):
            value = [value]
        return tuple(to_si(v, meta["list"], f"{full}[{i}]") for i, v in enumerate(value))
    if meta.get("strings"):
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise ModelError(f"{full} = {shown(value)} must be a list of strings.")
        return tuple(value)
    if "tuple" in meta:
        n = meta["tuple"]
        if not isinstance(value, list) or len(value) != n:
            raise ModelError(f"{full} = {shown(value)} must be a list of {n} values.")
        return tuple(to_si(v, meta.get("dim", "dimensionless"), f"{full}[{i}]") for i, v in enumerate(value))
    if "dim" in meta:
        return to_si(value, meta["dim"], full)
    if meta.get("integer"):
        return read_integer(value, full)
    if "choices" in meta:
        if value not in meta["choices"]:
            close = difflib.get_close_matches(str(value), meta["choices"], n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ModelError(f"{full} = {shown(value)} is not one of {', '.join(meta['choices'])}{hint}.")
        return value
    if annotation == "bool" and not isinstance(value, bool):
        raise ModelError(f"{full} = {shown(value)} must be true or false.")
    if annotation.startswith("str") and not isinstance(value, str):
        raise ModelError(f"{full} = {shown(value)} must be a string.")
    if isinstance(value, str) and any(ord(c) < 32 or ord(c) == 127 for c in value):
        raise ModelError(f"{full} = {shown(value)} contains control characters; use printable text.")
    if isinstance(value, float) and not math.isfinite(value):
        raise ModelError(f"{full} = {value!r} is not finite.")
    return value


def load_mesh_pair(path: str | Path, overrides: list[str] | tuple[str, ...] = (), mesh: str | None = None) -> GearPair:
    """The pair model of one mesh of a train file at its operating point in the train (``mesh``: its name), or the
    pair of a pair file (``mesh`` None)."""
    path = Path(path)
    if not is_train(read_toml(path)):
        if mesh is not None:
            raise ModelError(f"--mesh {mesh}: {str(path)!r} is a pair file (one mesh); leave --mesh out.")
        return load_model(path, overrides)
    train = load_train(path, overrides)
    if not train.meshes:
        sets = ", ".join(repr(name) for name in train.planetary)
        raise ModelError(f"{str(path)!r} has no parallel-axis mesh (planetary set {sets} only) and this command "
                         "takes one gear pair; a planetary set runs with run, sweep, campbell, compare and scene.")
    if mesh not in train.meshes:
        given = "" if mesh is None else f"--mesh {mesh} is not a mesh of the train; "
        raise ModelError(f"{given}{str(path)!r} is a gear-train file: give --mesh NAME, one of "
                         f"{', '.join(train.meshes)}.")
    return train.meshes[mesh].pair
