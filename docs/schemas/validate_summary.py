#!/usr/bin/env python3
"""Validates skinbot summary.json files against the JSON Schemas beside this script.

    validate_summary.py COMMAND SUMMARY.json...   COMMAND: design, run, simulate or plan
    validate_summary.py --check-schemas           every schema is a valid draft 2020-12 schema
                                                  and every numeric key carries its unit

Exit 0 when everything is valid, 1 when something is not (each error printed with its JSON
path), 2 on bad usage or when python3-jsonschema is missing. Uses Debian's python3-jsonschema
(4.10 in Debian 12), an independent validator.
"""
import json
import pathlib
import re
import sys

HERE = pathlib.Path(__file__).resolve().parent
COMMANDS = ("design", "run", "simulate", "plan")
# A unit in the key name: the suffixes the summaries use.
UNIT_SUFFIX = re.compile(
    r"_(m|s|ms|kg|n|nm|pa|j|deg|rad|m2|m3|cm3|m_s|rad_s|kg_m3|kgm2|v|hz|us|px|rel|10deg|per_s)$")
# Or a unit in brackets at the end of the description: "[N·m]", "[count]", "[dimensionless]".
UNIT_IN_DESCRIPTION = re.compile(r"\[[^\]]+\]\s*$")


def load_schema(command):
    return json.loads((HERE / f"{command}.schema.json").read_text())


def unitless_numbers(schema, name="", path="$"):
    """JSON paths of numeric keys with no unit in their name (or an enclosing map's name) nor
    in their description."""
    out = []
    types = schema.get("type", [])
    types = types if isinstance(types, list) else [types]
    numeric = "number" in types or "integer" in types
    if numeric and not UNIT_SUFFIX.search(name) and not UNIT_IN_DESCRIPTION.search(
            schema.get("description", "")):
        out.append(path)
    for key, sub in schema.get("properties", {}).items():
        out += unitless_numbers(sub, key, f"{path}.{key}")
    if isinstance(schema.get("additionalProperties"), dict):
        out += unitless_numbers(schema["additionalProperties"], name, f"{path}.*")
    if isinstance(schema.get("items"), dict):
        out += unitless_numbers(schema["items"], name, f"{path}[]")
    return out


def main(argv):
    try:
        import jsonschema
    except ImportError:
        print("validate_summary: python3-jsonschema is missing (apt-get install python3-jsonschema)",
              file=sys.stderr)
        return 2
    if argv == ["--check-schemas"]:
        bad = 0
        for command in COMMANDS:
            schema = load_schema(command)
            try:
                jsonschema.Draft202012Validator.check_schema(schema)
            except jsonschema.SchemaError as e:
                print(f"{command}.schema.json: not a valid schema: {e.message}")
                bad += 1
            if "schema_version" not in schema.get("required", []):
                print(f"{command}.schema.json: schema_version is not required")
                bad += 1
            for path in unitless_numbers(schema):
                print(f"{command}.schema.json: {path}: a number with no unit in its name "
                      "nor in brackets at the end of its description")
                bad += 1
        print(f"validate_summary: {len(COMMANDS)} schemas, {bad} problems")
        return 1 if bad else 0
    if len(argv) < 2 or argv[0] not in COMMANDS:
        print(__doc__, file=sys.stderr)
        return 2
    validator = jsonschema.Draft202012Validator(load_schema(argv[0]))
    bad = 0
    for f in argv[1:]:
        try:
            summary = json.loads(pathlib.Path(f).read_text())
        except (OSError, ValueError) as e:
            print(f"{f}: cannot be read as JSON: {e}")
            bad += 1
            continue
        for e in sorted(validator.iter_errors(summary), key=lambda e: list(e.absolute_path)):
            path = "$" + "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in e.absolute_path)
            print(f"{f}: {path}: {e.message}")
            bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
