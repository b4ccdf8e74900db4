"""Campaign configurations: data, not code (`campaign/configurations.json` by default).

A configuration is a name and start values of AerostatFTC.fmu by variable name. They are
checked and resolved against the FMU's model description before anything runs:

- the variable must exist and be settable (causality parameter or input, not constant), and
  must not be one a scenario sets (faults, start, target, wind);
- an Enumeration takes an item NAME (e.g. "qp"), resolved to its number from the model
  description (never a hard-coded number; a number is refused);
- a Boolean takes true/false, an Integer an integer, a Real a finite number.
"""

import json
import math
import pathlib

from .scenarios import SCENARIO_VARIABLES

DEFAULT_FILE = pathlib.Path(__file__).with_name("configurations.json")


class ConfigurationError(ValueError):
    """A configuration file, name or value that cannot be used."""


def load(path=DEFAULT_FILE):
    """The file's {'default': [names], 'configurations': {name: {...}}}."""
    path = pathlib.Path(path)
    try:
        data = json.loads(path.read_text())
    except OSError as e:
        raise ConfigurationError(f"cannot read the configurations file {path}: {e}") from e
    except json.JSONDecodeError as e:
        raise ConfigurationError(f"configurations file {path} is not valid JSON: {e}") from e
    configs = data.get("configurations") if isinstance(data, dict) else None
    if not isinstance(configs, dict) or not configs:
        raise ConfigurationError(f"configurations file {path} has no 'configurations' object")
    for name, entry in configs.items():
        if not isinstance(entry, dict) or not isinstance(entry.get("start_values"), dict):
            raise ConfigurationError(
                f"configuration '{name}' in {path} has no 'start_values' object"
            )
    default = data.get("default", list(configs))
    if not isinstance(default, list) or not all(isinstance(n, str) for n in default):
        raise ConfigurationError(f"'default' in {path} must be a list of configuration names")
    return dict(default=default, configurations=configs, path=str(path))


def select(loaded, names):
    """The requested names (the file's default when `names` is empty), every one known."""
    names = list(names) if names else list(loaded["default"])
    if not names:
        raise ConfigurationError("no configuration requested and the file has no default")
    known = loaded["configurations"]
    unknown = [n for n in names if n not in known]
    if unknown:
        raise ConfigurationError(
            f"unknown configuration {', '.join(repr(n) for n in unknown)} "
            f"(known in {loaded['path']}: {', '.join(sorted(known))})"
        )
    if len(set(names)) != len(names):
        raise ConfigurationError(f"a configuration is named twice: {names}")
    return names


def enum_items(md):
    """Item numbers of the Enumeration variables: {'allocator': {'pinv': 1, 'qp': 2}, ...}."""
    types = {t.name: t for t in md.typeDefinitions}
    out = {}
    for v in md.modelVariables:
        if v.type == "Enumeration":
            t = types[v.declaredType.name]
            out[v.name] = {item.name: int(item.value) for item in t.items}
    return out


def resolve(name, entry, md):
    """The start values of configuration `name`, checked against the model description, with
    every Enumeration item name replaced by its number."""
    variables = {v.name: v for v in md.modelVariables}
    items = enum_items(md)
    out = {}
    for var, value in entry["start_values"].items():
        where = f"configuration '{name}': variable '{var}'"
        v = variables.get(var)
        if v is None:
            raise ConfigurationError(
                f"{where} is not in the model description of {md.modelName}"
            )
        if var in SCENARIO_VARIABLES:
            raise ConfigurationError(f"{where} is set by every scenario, not by a configuration")
        if v.causality not in ("parameter", "input") or v.variability == "constant":
            raise ConfigurationError(
                f"{where} cannot be set (causality {v.causality}, variability {v.variability})"
            )
        if v.type == "Enumeration":
            if not isinstance(value, str) or value not in items[var]:
                raise ConfigurationError(
                    f"{where}: {value!r} is not an item of {v.declaredType.name} "
                    f"(give one of {', '.join(items[var])} by name)"
                )
            out[var] = items[var][value]
        elif v.type == "Boolean":
            if not isinstance(value, bool):
                raise ConfigurationError(f"{where} is Boolean: {value!r} is not true or false")
            out[var] = value
        elif v.type == "Integer":
            if isinstance(value, bool) or not isinstance(value, int):
                raise ConfigurationError(f"{where} is an Integer: {value!r} is not an integer")
            out[var] = value
        elif v.type == "Real":
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ConfigurationError(f"{where} is a Real: {value!r} is not a number")
            if not math.isfinite(value):
                raise ConfigurationError(f"{where}: {value!r} is not finite")
            out[var] = float(value)
        else:
            raise ConfigurationError(f"{where} has type {v.type}, which a campaign cannot set")
    return out


def resolve_all(loaded, names, md):
    """{name: resolved start values} for the selected names."""
    return {n: resolve(n, loaded["configurations"][n], md) for n in names}


def pairs(resolved, md):
    """(qp name, pinv name) for each two selected configurations whose start values differ
    only in `allocator` (qp against pinv), in the order of the selection."""
    qp = enum_items(md)["allocator"]["qp"]
    pinv = enum_items(md)["allocator"]["pinv"]
    out = []
    for a, va in resolved.items():
        if va.get("allocator") != qp:
            continue
        rest = {k: x for k, x in va.items() if k != "allocator"}
        for b, vb in resolved.items():
            if vb.get("allocator") == pinv and {k: x for k, x in vb.items() if k != "allocator"} == rest:
                out.append((a, b))
    return out
