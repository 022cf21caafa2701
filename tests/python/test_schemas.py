#!/usr/bin/env python3
"""The JSON schemas as a user's tools read them (jsonschema 4, Debian's python3-jsonschema):
every shipped scene and figure set validates offline, the figure set's "$ref" to the scene
schema resolving beside it (no $id sends it to a host), and the cross-key rules the schemas
state refuse what the parser refuses (`repose check`, exit 2) and accept what it accepts.

  test_schemas.py REPOSE ROOT
"""
import glob, json, os, subprocess, sys, tempfile

import jsonschema

repose, root = sys.argv[1], sys.argv[2]
schema_dir = os.path.abspath(os.path.join(root, "configs", "schema"))


def validator(name):
    path = os.path.join(schema_dir, name)
    schema = json.load(open(path))
    resolver = jsonschema.RefResolver(base_uri="file://" + path, referrer=schema)
    return jsonschema.Draft202012Validator(schema, resolver=resolver)


scene, figure_set = validator("scene.schema.json"), validator("figure_set.schema.json")
checked = 0
for path in glob.glob(os.path.join(root, "configs", "examples", "*.json")):
    scene.validate(json.load(open(path)))
    checked += 1
for path in glob.glob(os.path.join(root, "configs", "figures", "*.json")):
    figure_set.validate(json.load(open(path)))
    checked += 1
print("ok: %d shipped scenes and figure sets validate offline" % checked)

# The cross-key rules: the schema's verdict must be the parser's.
cases = [
    ({"phases": {"measure_max_rev": 4}}, False),
    ({"phases": {"length": "accuracy", "measure_max_rev": 4}}, True),
    ({"analysis": {"target_error_deg": 0.2}}, False),
    ({"analysis": {"target_error_endcap_deg": 0.2}}, False),
    ({"phases": {"length": "accuracy"}, "analysis": {"target_error_deg": 0.2}}, True),
    ({"phases": {"length": "fixed"}, "analysis": {"target_error_zeta_rel": 0.1}}, False),
    ({"contact": {"stiffness_n_m": 1000, "contact_time_s": 0.001}}, False),
    ({"contact": {"contact_time_s": 0.001}}, True),
    ({"drum": {"axial_boundary": "periodic"}, "analysis": {"needs": ["theta_endcap"]}}, False),
    ({"drum": {"axial_boundary": "periodic"}, "analysis": {"needs": ["theta_middle"]}}, True),
    ({"drum": {"axial_boundary": "caps"}, "analysis": {"needs": ["profile"]}}, True),
]
with tempfile.TemporaryDirectory() as work:
    for k, (doc, ok) in enumerate(cases):
        schema_ok = scene.is_valid(doc)
        path = os.path.join(work, "case%d.json" % k)
        json.dump(doc, open(path, "w"))
        rc = subprocess.run([repose, "check", path], capture_output=True).returncode
        assert schema_ok == ok, ("schema", doc, schema_ok)
        assert (rc == 0) == ok and rc in (0, 2), ("parser", doc, rc)
print("ok: %d cross-key cases: schema and parser agree" % len(cases))
