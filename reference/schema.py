"""The scene file's JSON Schema (public/scene.schema.json, generated from the TypeScript engine's zod schema by
`npm run schema`): one statement of every field's type, range, required and unknown keys and default, read by
both loaders so that they refuse the same files. This module checks a parsed scene against it, says what is wrong
in the reference's words with the field's path (`particles[0].discs[1].radius: must be > 0`), and fills in the
defaults the schema states. The rules that relate fields to each other are scene.py's.
"""
from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import jsonschema

SCHEMA_FILE = Path(__file__).resolve().parents[1] / "public" / "scene.schema.json"
MIN_POSITIVE = 1e-100  # the schema's least positive size (docs/scene-format.md, top)
MAX_MAGNITUDE = 1e100  # and every number's bound


SCHEMA = json.loads(SCHEMA_FILE.read_text(encoding="utf-8"))
VALIDATOR = jsonschema.validators.validator_for(SCHEMA)(SCHEMA)

TYPE_WORDS = {"number": "a number", "integer": "an integer", "string": "a string", "boolean": "true or false",
              "array": "an array", "object": "an object", "null": "null"}


def path_text(parts) -> str:
    """("particles", 0, "discs", 1, "radius") -> "particles[0].discs[1].radius"."""
    out = ""
    for part in parts:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _union_error(error):
    """For a value no form of a union matches, the error to report, as the TypeScript loader chooses it: a
    discriminated union (zod's discriminatedUnion, "oneOf" here, e.g. a particle group's `kind`) reports the form
    its discriminant names, or None when it names none (then say which values it takes); a plain union ("anyOf",
    e.g. `run`) the form with the fewest errors (on a tie: one that the value gives its const key, then the first)."""
    branches: dict[int, list] = {}
    for inner in error.context:
        branches.setdefault(inner.relative_schema_path[0], []).append(inner)
    named = {k: b for k, b in branches.items() if not any(e.validator == "const" for e in b)}
    if error.validator == "oneOf":
        return _most_relevant(min(named.values(), key=len)) if named else None

    def gives_discriminant(k: int) -> bool:  # the value has the form's const key, with its value
        properties = error.schema[error.validator][k].get("properties", {})
        return isinstance(error.instance, dict) and any(
            "const" in sub and key in error.instance and error.instance[key] == sub["const"]
            for key, sub in properties.items())

    def nearness(k: int) -> tuple:
        return len(branches[k]), k not in named, not gives_discriminant(k), k

    return _most_relevant(branches[min(branches, key=nearness)])


def _message(error) -> tuple[str, str]:
    """(path, message) of one schema error, in the reference's words."""
    while error.validator in ("oneOf", "anyOf") and error.context:
        inner = _union_error(error)
        if inner is None:
            const = min((e for e in error.context if e.validator == "const"), key=lambda e: len(e.absolute_path))
            values = [b["properties"][const.absolute_path[-1]]["const"] for b in error.schema[error.validator]]
            return path_text(const.absolute_path), "must be one of " + ", ".join(json.dumps(v) for v in values)
        error = inner
    path, value, schema, kind = list(error.absolute_path), error.validator_value, error.schema, error.validator
    if kind == "additionalProperties":
        extra = [k for k in error.instance if k not in schema.get("properties", {})]
        return path_text(path + extra[:1]), "unknown key"
    if kind == "required":
        missing = [k for k in value if k not in error.instance]
        return path_text(path + missing[:1]), "is required"
    if "propertyNames" in error.schema_path:  # a key of a record (a material's name)
        path.append(error.instance)
    if kind == "type":
        if schema.get("prefixItems") and schema.get("minItems") == schema.get("maxItems"):
            return path_text(path), f"must be an array of {schema['minItems']} numbers"
        return path_text(path), "must be " + TYPE_WORDS.get(value, value)
    tuple_of = schema.get("prefixItems") and schema.get("minItems") == schema.get("maxItems")
    if kind in ("minItems", "maxItems", "items") and tuple_of:
        return path_text(path), f"must be an array of {schema['minItems']} numbers"
    return path_text(path), _bound_words(kind, value, schema, error.instance) or error.message


def _number_text(value) -> str:
    return format(value, ".15g")


def _interval(schema: dict) -> str | None:
    """A number's range as an interval, "(0, 1]", when it has two bounds of its own (not only the +-1e100 of
    every number or the 1e-100 of every positive size); None otherwise."""
    low = [("(", 0) if v == MIN_POSITIVE else ("[", v) for v in [schema.get("minimum")] if v is not None]
    low += [("(", v) for v in [schema.get("exclusiveMinimum")] if v is not None]
    high = [("]", v) for v in [schema.get("maximum")] if v is not None]
    high += [(")", v) for v in [schema.get("exclusiveMaximum")] if v is not None]
    if not low or not high or high[0][1] == MAX_MAGNITUDE or low[0][1] == -MAX_MAGNITUDE:
        return None
    return f"{low[0][0]}{_number_text(low[0][1])}, {_number_text(high[0][1])}{high[0][0]}"


def _bound_words(kind: str, value, schema: dict, instance) -> str:
    """A range, length or choice in the reference's words ("" for a keyword not listed: jsonschema's own)."""
    if kind in ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum") and _is_number(value):
        interval = _interval(schema)
        if interval is not None:
            return f"must be in {interval}"
        if abs(value) == MAX_MAGNITUDE:  # every number's bound (docs/scene-format.md, top)
            return f"must be within +-{MAX_MAGNITUDE:g}"
        if kind == "minimum" and value == MIN_POSITIVE:  # every positive size's
            return "must be > 0" if instance <= 0 else f"must be >= {MIN_POSITIVE:g}"
        sign = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=", "exclusiveMaximum": "<"}[kind]
        return f"must be {sign} {_number_text(value)}"
    if kind == "enum" and isinstance(value, list):
        return "must be one of " + ", ".join(json.dumps(v) for v in value)
    if kind == "const":
        return f"must be {json.dumps(value)}"
    counts = {"minItems": "must have at least {} item(s)", "maxItems": "must have at most {} items",
              "minLength": "must have at least {} character(s)", "maxLength": "must have at most {} characters"}
    if kind in counts:
        return counts[kind].format(value)
    if kind == "pattern":  # the one pattern: names of materials and circles
        return "name must be 1-64 characters of [A-Za-z0-9_-]"
    return ""


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _most_relevant(errors):
    """jsonschema's choice among errors (best_match's), without its descent into a union's forms: _message
    chooses the form as the TypeScript loader does."""
    errors = list(errors)
    return max(errors, key=jsonschema.exceptions.relevance) if errors else None


def check(raw: Any) -> tuple[str, str] | None:
    """The most relevant schema error of `raw` as (path, message), or None when it satisfies the schema."""
    error = _most_relevant(VALIDATOR.iter_errors(raw))
    return None if error is None else _message(error)


def _branch(schema: dict, value: Any) -> dict:
    for key in ("oneOf", "anyOf"):
        for branch in schema.get(key, ()):
            if jsonschema.validators.validator_for(SCHEMA)(branch).is_valid(value):
                return branch
    return schema


def with_defaults(value: Any, schema: dict = SCHEMA) -> Any:
    """A copy of a valid `value` with the schema's defaults filled in wherever a key is absent, numbers as float
    and integers as int (JSON does not tell 1 from 1.0)."""
    schema = _branch(schema, value)
    if isinstance(value, dict):
        out = {}
        properties = schema.get("properties", {})
        for key, sub in properties.items():
            if key in value:
                out[key] = with_defaults(value[key], sub)
            elif "default" in sub:
                out[key] = with_defaults(copy.deepcopy(sub["default"]), sub)
        extra = schema.get("additionalProperties")
        for key, item in value.items():
            if key not in properties:
                out[key] = with_defaults(item, extra) if isinstance(extra, dict) else item
        return out
    if isinstance(value, list):
        prefix = schema.get("prefixItems", [])
        items = schema.get("items")
        return [with_defaults(item, prefix[k] if k < len(prefix) else (items if isinstance(items, dict) else {}))
                for k, item in enumerate(value)]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return value
    return int(value) if schema.get("type") == "integer" else float(value)
