"""Config validation run when the workflow starts, before any simulation.

Every error names the config key and the allowed range, e.g.
    config key 'uniaxial_compression.dt_fraction': -0.5 is outside the allowed range (0, 1]
"""
import os

import jsonschema
import pandas as pd
import yaml


class ConfigError(ValueError):
    """A config value outside its allowed range (raised before any simulation starts)."""


# Physical ranges of the per-row parameters of a compression parameter-set table.
PARAMETER_SET_RANGES = {
    "density_kg_m3": (0.0, None, "(0, inf)"),
    "micro_young": (0.0, None, "(0, inf)"),
    "micro_poisson": (-1.0, 0.5, "(-1, 0.5]"),
    "micro_cohesion": (0.0, None, "(0, inf)"),
    "tan_angle": (None, None, "[0, inf)"),
}
PARAMETER_SET_COLUMNS = ["set_id", "density_kg_m3", "micro_young", "micro_poisson", "micro_cohesion", "tan_angle"]


def _key(path):
    return ".".join(str(p) for p in path) or "<top level>"


def _allowed(schema):
    """Human-readable allowed range or values of one schema node."""
    if "enum" in schema:
        return "one of " + ", ".join(repr(v) for v in schema["enum"])
    if "const" in schema:
        return repr(schema["const"])
    lo = schema.get("minimum", schema.get("exclusiveMinimum"))
    hi = schema.get("maximum", schema.get("exclusiveMaximum"))
    if lo is None and hi is None:
        return schema.get("description") or schema.get("type", "see config/schema.yaml")
    left = "(" if "exclusiveMinimum" in schema or lo is None else "["
    right = ")" if "exclusiveMaximum" in schema or hi is None else "]"
    return f"{left}{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}{right}"


def _message(error):
    key = _key(error.absolute_path)
    if error.validator == "required":
        missing = error.message.split("'")[1]
        return f"config key '{_key(list(error.absolute_path) + [missing])}' is missing (required)"
    if error.validator == "additionalProperties":
        return f"config key '{key}': {error.message} (allowed keys are listed in config/schema.yaml)"
    if error.validator in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum", "enum", "const", "oneOf"):
        return f"config key '{key}': {error.instance!r} is outside the allowed range {_allowed(error.schema)}"
    if error.validator in ("minItems", "maxItems"):
        return f"config key '{key}': {error.instance!r} has the wrong length ({error.message})"
    return f"config key '{key}': {error.message}"


def validate_config(config, schema_path, basedir="."):
    """Raise ConfigError listing every problem; checks the schema, then cross-key rules."""
    with open(schema_path) as f:
        schema = yaml.safe_load(f)
    validator = jsonschema.Draft7Validator(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path)))
    problems = [_message(e) for e in errors]
    for name, spec in (config.get("packings") or {}).items():
        rr = spec.get("radius_range")
        if isinstance(rr, list) and len(rr) == 2 and all(isinstance(r, (int, float)) for r in rr) and rr[0] > rr[1]:
            problems.append(f"config key 'packings.{name}.radius_range': {rr} is inverted; "
                            "allowed is [rmin, rmax] with 0 < rmin <= rmax")
        dims = spec.get("dims")
        want = {"cylinder": 2, "box": 3, "slab": 3}.get(spec.get("shape"))
        if want and isinstance(dims, list) and len(dims) != want:
            problems.append(f"config key 'packings.{name}.dims': a {spec['shape']} takes {want} dimensions, got {dims}")
    for scene in config.get("scenes", []):
        if scene not in config:
            problems.append(f"config key '{scene}' is missing (required because scenes lists it)")
            continue
        packing = config[scene].get("packing")
        if packing is not None and packing not in (config.get("packings") or {}):
            problems.append(f"config key '{scene}.packing': {packing!r} is not one of the packings "
                            f"{sorted(config.get('packings') or {})}")
    # Brazilian test: every disc named in brazilian.packings is a cylinder packing (axis z = disc axis).
    for k, name in enumerate((config.get("brazilian") or {}).get("packings") or []):
        spec = (config.get("packings") or {}).get(name)
        if spec is None:
            problems.append(f"config key 'brazilian.packings[{k}]': {name!r} is not one of the packings "
                            f"{sorted(config.get('packings') or {})}")
        elif spec.get("shape") != "cylinder":
            problems.append(f"config key 'brazilian.packings[{k}]': {name!r} has shape {spec.get('shape')!r}; "
                            "allowed is 'cylinder' (a disc: [radius, thickness])")
    if not problems and "uniaxial_compression" in config.get("scenes", []):
        try:
            load_parameter_sets(config["uniaxial_compression"], basedir)
        except ConfigError as e:
            problems.append(str(e))
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))


def load_parameter_sets(scene, basedir="."):
    """The scene's parameter-set table (CSV named in the config), checked row by row, indexed by set_id."""
    path = scene["parameter_sets"]
    path = path if os.path.isabs(path) else os.path.join(basedir, path)
    key = "uniaxial_compression.parameter_sets"
    if not os.path.exists(path):
        raise ConfigError(f"config key '{key}': file {path} does not exist")
    table = pd.read_csv(path)
    missing = [c for c in PARAMETER_SET_COLUMNS if c not in table.columns]
    if missing:
        raise ConfigError(f"config key '{key}': {path} lacks the columns {missing}")
    if table.set_id.duplicated().any():
        raise ConfigError(f"config key '{key}': duplicate set_id {sorted(table.set_id[table.set_id.duplicated()])}")
    for column, (lo, hi, allowed) in PARAMETER_SET_RANGES.items():
        for set_id, value in zip(table.set_id, table[column]):
            low_ok = lo is None and value >= 0 or lo is not None and value > lo
            high_ok = hi is None or value <= hi
            if not (low_ok and high_ok):
                raise ConfigError(f"config key '{key}' ({path}, set {set_id}, column {column}): "
                                  f"{value} is outside the allowed range {allowed}")
    table = table.set_index("set_id", drop=False)
    sets = scene["sets"]
    if sets != "all":
        unknown = [s for s in sets if s not in table.index]
        if unknown:
            raise ConfigError(f"config key 'uniaxial_compression.sets': {unknown} are not set_id values of {path}")
        table = table.loc[sets]
    return table
