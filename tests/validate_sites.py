#!/usr/bin/python3
"""Validates site files against sites/site.schema.json (Debian's python3-jsonschema).

usage: validate_sites.py [--dzbrief EXE] SCHEMA SITE... [--expect-invalid SITE...]

Every file before --expect-invalid must validate; every file after it must
not (the listed expected failures). With --dzbrief, `EXE site check` must
agree on each file (exit 0 for the valid, 2 for the invalid). Exits 1 with
each problem printed.
"""
import json
import subprocess
import sys

from jsonschema import Draft202012Validator


def main(argv):
    args = argv[1:]
    dzbrief = None
    if args[:1] == ["--dzbrief"]:
        dzbrief, args = args[1], args[2:]
    schema_path, rest = args[0], args[1:]
    cut = rest.index("--expect-invalid") if "--expect-invalid" in rest else len(rest)
    valid, invalid = rest[:cut], rest[cut + 1:]
    with open(schema_path, encoding="utf-8") as f:
        schema = json.load(f)
    Draft202012Validator.check_schema(schema)
    validator = Draft202012Validator(schema)
    failed = False
    for path, want_valid in [(p, True) for p in valid] + [(p, False) for p in invalid]:
        with open(path, encoding="utf-8") as f:
            errors = sorted(validator.iter_errors(json.load(f)), key=lambda e: list(e.path))
        if want_valid and errors:
            failed = True
            for e in errors:
                print(f"{path}: {'/'.join(map(str, e.path)) or '(top)'}: {e.message}")
        elif not want_valid and not errors:
            failed = True
            print(f"{path}: expected to fail the schema, but it validates")
        else:
            print(f"{path}: {'valid' if want_valid else 'invalid, as expected: ' + errors[0].message[:200]}")
        if dzbrief:
            status = subprocess.run([dzbrief, "site", "check", path], capture_output=True, text=True).returncode
            if status != (0 if want_valid else 2):
                failed = True
                print(f"{path}: dzbrief site check exited {status}, but the schema says {'valid' if want_valid else 'invalid'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
