#!/usr/bin/env python3
"""Checks every shipped experiment file against experiments/experiment.schema.json (JSON Schema
2020-12), and that the schema refuses broken ones: an unknown key, an unknown metric, a panel kind
that does not exist. Exit 0 when all hold."""
import copy, glob, json, os, sys
import jsonschema

root = sys.argv[1]
schema = json.load(open(os.path.join(root, "experiments/experiment.schema.json")))
jsonschema.Draft202012Validator.check_schema(schema)
v = jsonschema.Draft202012Validator(schema)
files = sorted(glob.glob(os.path.join(root, "experiments/*.json")) + glob.glob(os.path.join(root, "experiments/examples/*.json")))
files = [f for f in files if not f.endswith(".schema.json")]
bad = 0
for f in files:
    doc = json.load(open(f))
    errs = list(v.iter_errors(doc))
    for e in errs:
        print(f"{f}: /{'/'.join(map(str, e.absolute_path))}: {e.message[:300]}")
    bad += len(errs)
    print(f"{os.path.relpath(f, root)}: {'ok' if not errs else str(len(errs)) + ' errors'}")
assert len(files) >= 4, files
paper = json.load(open(os.path.join(root, "experiments/paper.json")))
for what, mutate in [
    ("an unknown top-level key", lambda d: d.__setitem__("colour", 1)),
    ("an unknown metric", lambda d: d["claims"][0]["numbers"].__setitem__("x", {"metric": "average", "case": "a/b", "column": "y"})),
    ("a panel kind that does not exist", lambda d: d["figures"][0]["panels"][0].__setitem__("kind", "pie")),
    ("a study without cases", lambda d: d["studies"][0].__setitem__("cases", [])),
    ("a series without a case", lambda d: d["figures"][0]["panels"][0]["series"][0].pop("case")),
]:
    d = copy.deepcopy(paper)
    mutate(d)
    if v.is_valid(d):
        print(f"the schema accepts {what}")
        bad += 1
sys.exit(1 if bad else 0)
