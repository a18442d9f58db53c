#!/usr/bin/python3
"""Validates recorded HTTP responses against the OpenAPI 3.1 document that declares them.

Usage: openapi_responses_check.py OPENAPI.json MANIFEST [--require-all]

MANIFEST has one line per response: `METHOD PATH_TEMPLATE STATUS BODY_FILE`, PATH_TEMPLATE as
the document names the path (/v1/tags/{epc}). Every response must be declared for its path,
method and status, and its body must match the schema declared for it. With --require-all,
every response the document declares (but 500) must have been seen at least once.
Needs Debian's python3-jsonschema (deploy/install-deps.sh).
"""
import json
import sys

import jsonschema
from jsonschema import Draft202012Validator, RefResolver


def resolve(doc, node):
    while isinstance(node, dict) and "$ref" in node:
        ref = node["$ref"]
        assert ref.startswith("#/"), ref
        node = doc
        for part in ref[2:].split("/"):
            node = node[part]
    return node


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    require_all = "--require-all" in sys.argv
    doc = json.load(open(args[0]))
    Draft202012Validator.check_schema({"$defs": doc["components"]["schemas"]})
    resolver = RefResolver(base_uri="", referrer=doc)
    seen = set()
    failures = 0
    lines = [l.split() for l in open(args[1]) if l.strip()]
    for method, template, status, body_file in lines:
        key = (template, method.lower(), status)
        seen.add(key)
        where = f"{method} {template} -> {status} ({body_file})"
        operation = doc["paths"].get(template, {}).get(method.lower())
        if operation is None:
            print(f"FAIL {where}: no such operation in the document")
            failures += 1
            continue
        response = operation["responses"].get(status)
        if response is None:
            print(f"FAIL {where}: status not declared")
            failures += 1
            continue
        response = resolve(doc, response)
        schema = response["content"]["application/json"]["schema"]
        try:
            body = json.load(open(body_file))
        except ValueError as e:
            print(f"FAIL {where}: body is not JSON: {e}")
            failures += 1
            continue
        try:
            Draft202012Validator(schema, resolver=resolver).validate(body)
        except jsonschema.ValidationError as e:
            print(f"FAIL {where}: {e.message} at {list(e.absolute_path)}")
            failures += 1
    declared = {(p, m, s) for p, ops in doc["paths"].items() for m, op in ops.items()
                for s in op["responses"]}
    missing = sorted(k for k in declared - seen if k[2] != "500")
    if require_all and missing:
        for p, m, s in missing:
            print(f"FAIL never seen: {m.upper()} {p} -> {s}")
        failures += len(missing)
    print(f"openapi check: {len(lines)} responses, {len(seen)} distinct (path, method, status) "
          f"of {len(declared)} declared; {failures} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
