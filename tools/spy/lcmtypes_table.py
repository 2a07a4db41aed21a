"""Fingerprint -> LCM class table built from the generated Python packages (drake, hrc)."""

import importlib
import math
import pkgutil

PACKAGES = ("drake", "hrc")


def build_table(packages=PACKAGES):
    """{8-byte packed fingerprint: class} over every lcm-gen class of the packages.

    Raises ValueError naming the packages when none can be imported (PYTHONPATH lacks the
    generated types)."""
    table, missing = {}, []
    for name in packages:
        try:
            pkg = importlib.import_module(name)
        except ImportError:
            missing.append(name)
            continue
        for info in pkgutil.iter_modules(pkg.__path__):
            mod = importlib.import_module(f"{name}.{info.name}")
            cls = getattr(mod, info.name, None)
            if cls is not None and hasattr(cls, "_get_packed_fingerprint"):
                table[cls._get_packed_fingerprint()] = cls
    if not table:
        raise ValueError("no LCM Python types found (packages %s): put $(BUILD)/lcmtypes/python on PYTHONPATH"
                         % ", ".join(missing or packages))
    return table


def type_name(cls):
    """'hrc.lcmt_fw_telemetry' for a generated class."""
    return f"{cls.__module__.split('.')[0]}.{cls.__name__}"


def decode(table, data):
    """(class, message) for a payload, (None, None) for an unknown fingerprint or a bad payload."""
    cls = table.get(bytes(data[:8]))
    if cls is None:
        return None, None
    try:
        return cls, cls.decode(data)
    except Exception:  # a payload that does not decode (ValueError, struct.error, ...)
        return cls, None


def to_plain(value):
    """A decoded message (or field) as JSON-ready data: messages -> dicts by field, tuples ->
    lists, NaN/Inf -> None."""
    if hasattr(value, "__slots__") and hasattr(value, "_get_packed_fingerprint"):
        return {k: to_plain(getattr(value, k)) for k in value.__slots__}
    if isinstance(value, (list, tuple)):
        return [to_plain(v) for v in value]
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, bytes):
        return value.hex()
    return value


def utime_of(table, data):
    """[s] the message's leading int64 utime field (every drake.* and hrc.* type of this project
    starts with one), or None for an unknown type."""
    cls = table.get(bytes(data[:8]))
    if cls is None or len(data) < 16 or not cls.__slots__ or cls.__slots__[0] != "utime":
        return None
    return int.from_bytes(bytes(data[8:16]), "big", signed=True) * 1e-6


# Integer fields shown with their names: (field, prefix of the type's constants). Constants of the
# generated class are the one source (lcmtypes/*.lcm), e.g. MODE_HOLD = 3 -> "HOLD".
NAMED_FIELDS = (("mode", "MODE_"), ("mode_prev", "MODE_"), ("cause", "CAUSE_"), ("reason", "REASON_"),
                ("kind", "KIND_"), ("why", "WHY_"), ("command", "COMMAND_"), ("time_law", "LAW_"),
                ("robot_mode", "k"), ("control_mode", "CONTROL_MODE_"))


def constant_names(cls, prefix):
    """{value: NAME} of the class constants starting with prefix (prefix removed)."""
    out = {}
    for k in dir(cls):
        if k.startswith(prefix) and k[len(prefix):] and not k.startswith("_"):
            v = getattr(cls, k)
            if isinstance(v, int) and not isinstance(v, bool):
                out.setdefault(v, k[len(prefix):])
    return out


def named(msg):
    """to_plain(msg) plus '<field>_name' next to every field of NAMED_FIELDS the type has
    constants for (unknown values: '?')."""
    d = to_plain(msg)
    for f, prefix in NAMED_FIELDS:
        if f in d and isinstance(d[f], int):
            names = constant_names(type(msg), prefix)
            if names:
                d[f + "_name"] = names.get(d[f], "?")
    return d
