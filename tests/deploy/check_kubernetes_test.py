#!/usr/bin/python3
"""The structural check of deploy/kubernetes/ (check_kubernetes.py): the shipped files pass, and
each of a set of broken copies is refused with a message naming the problem."""

import copy
import glob
import os
import sys
import tempfile

import yaml

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_kubernetes  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def find(docs, kind, name=None):
    return [d for d in docs if d["kind"] == kind and (name is None or d["metadata"]["name"] == name)][0]


def server(docs):
    return find(docs, "Deployment", "synergosd")["spec"]["template"]["spec"]["containers"][0]


MUTATIONS = [
    ("no readiness probe", lambda d: server(d).pop("readinessProbe"), "readiness and liveness"),
    ("probe on an undeclared port", lambda d: server(d)["livenessProbe"]["grpc"].update(port=50052), "livenessProbe port"),
    ("misspelt field", lambda d: server(d).update(resorces={}), "unknown field 'resorces'"),
    ("request above limit", lambda d: server(d)["resources"]["requests"].update(memory="2Gi"), "exceeds the limit"),
    ("bad quantity", lambda d: server(d)["resources"]["limits"].update(cpu="two"), "expected a quantity"),
    ("selector mismatch", lambda d: find(d, "Deployment", "synergosd")["spec"]["selector"]["matchLabels"].update(
        {"app.kubernetes.io/component": "srv"}), "does not match the pod template"),
    ("autoscaler target missing", lambda d: find(d, "HorizontalPodAutoscaler")["spec"]["scaleTargetRef"].update(
        name="synergos-server"), "defined in no file"),
    ("claim missing", lambda d: d.remove(find(d, "PersistentVolumeClaim")), "which no file defines"),
    ("root allowed", lambda d: server(d)["securityContext"].update(allowPrivilegeEscalation=True), "allowPrivilegeEscalation"),
    ("service port", lambda d: find(d, "Service", "synergosd-pods")["spec"]["ports"][0].update(targetPort="grpx"),
     "targetPort"),
    ("budget selects nothing", lambda d: find(d, "PodDisruptionBudget", "synergosd")["spec"]["selector"]["matchLabels"].update(
        {"app.kubernetes.io/name": "other"}), "matches no pod template"),
    ("wrong type", lambda d: find(d, "Deployment", "synergosd")["spec"].update(replicas="2"), "expected an integer"),
]


def main():
    files = sorted(glob.glob(os.path.join(ROOT, "deploy", "kubernetes", "*.yaml")))
    assert files, "no Kubernetes files"
    errors, count = check_kubernetes.check_files(files)
    assert not errors, "\n".join(errors)
    print("ok: %d objects in %d files pass" % (count, len(files)))
    docs = [d for f in files for d in yaml.safe_load_all(open(f)) if d]
    with tempfile.TemporaryDirectory() as work:
        for what, mutate, expected in MUTATIONS:
            broken = copy.deepcopy(docs)
            mutate(broken)
            path = os.path.join(work, "all.yaml")
            with open(path, "w") as f:
                yaml.safe_dump_all(broken, f)
            errors, _ = check_kubernetes.check_files([path])
            assert any(expected in e for e in errors), "%s: expected an error with '%s', got %s" % (what, expected, errors)
            print("ok: %s refused (%s)" % (what, [e for e in errors if expected in e][0].split(": ", 1)[-1]))
    print("the structural check passes the shipped files and refuses %d broken copies" % len(MUTATIONS))


if __name__ == "__main__":
    main()
