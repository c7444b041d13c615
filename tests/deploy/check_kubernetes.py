#!/usr/bin/python3
"""Structural check of the Kubernetes files (deploy/kubernetes/*.yaml) without a cluster: every
document against a schema of the fields this project uses (types, required fields, unknown keys,
quantities), then the references between them (selectors match pod labels, probes and Services name
declared ports, volumes name declared claims and ConfigMaps, the autoscaler and the budgets target
objects that exist, requests do not exceed limits, containers run as non-root without privilege
escalation). Debian's kubectl 1.20 cannot validate offline; this is the test instead.

  check_kubernetes.py FILE...     exit 0 when every file passes, 1 with one line per problem"""

import re
import sys

import yaml

# ---------------------------------------------------------------- a small schema language
# A schema is: a type (str, int, bool), "quantity", "cpu", a list [schema], a dict
# {key: schema} where keys ending in "!" are required and "*" allows any key with that schema,
# or a tuple of alternatives.
QUANTITY = re.compile(r"^[0-9]+(\.[0-9]+)?(m|k|Ki|Mi|Gi|Ti|M|G|T)?$")

LABELS = {"*": str}
METADATA = {"name!": str, "namespace": str, "labels": LABELS, "annotations": LABELS}
SELECTOR = {"matchLabels!": LABELS}
PORT_REF = (int, str)
PROBE = {"grpc": {"port!": int, "service": str}, "httpGet": {"path!": str, "port!": PORT_REF},
         "tcpSocket": {"port!": PORT_REF}, "exec": {"command!": [str]},
         "initialDelaySeconds": int, "periodSeconds": int, "timeoutSeconds": int,
         "failureThreshold": int, "successThreshold": int}
RESOURCES = {"requests": {"cpu": "cpu", "memory": "quantity"}, "limits": {"cpu": "cpu", "memory": "quantity"}}
CONTAINER = {
    "name!": str, "image!": str, "imagePullPolicy": str, "command": [str], "args": [str],
    "env": [{"name!": str, "value": str}],
    "ports": [{"name": str, "containerPort!": int, "protocol": str}],
    "startupProbe": PROBE, "readinessProbe": PROBE, "livenessProbe": PROBE, "resources": RESOURCES,
    "securityContext": {"allowPrivilegeEscalation": bool, "readOnlyRootFilesystem": bool,
                        "runAsNonRoot": bool, "runAsUser": int, "capabilities": {"drop": [str], "add": [str]}},
    "volumeMounts": [{"name!": str, "mountPath!": str, "readOnly": bool, "subPath": str}],
}
POD_SPEC = {
    "containers!": [CONTAINER], "terminationGracePeriodSeconds": int, "hostNetwork": bool,
    "securityContext": {"runAsNonRoot": bool, "runAsUser": int, "runAsGroup": int, "fsGroup": int,
                        "seccompProfile": {"type!": str}},
    "volumes": [{"name!": str, "persistentVolumeClaim": {"claimName!": str, "readOnly": bool},
                 "emptyDir": {"sizeLimit": "quantity", "medium": str},
                 "configMap": {"name!": str}, "secret": {"secretName!": str}, "hostPath": {"path!": str, "type": str}}],
}
SCHEMAS = {
    ("apps/v1", "Deployment"): {
        "spec!": {"replicas": int, "selector!": SELECTOR,
                  "strategy": {"type": str, "rollingUpdate": {"maxUnavailable": PORT_REF, "maxSurge": PORT_REF}},
                  "template!": {"metadata!": {"labels!": LABELS, "annotations": LABELS}, "spec!": POD_SPEC}}},
    ("v1", "Service"): {
        "spec!": {"type": str, "clusterIP": str, "selector!": LABELS,
                  "ports!": [{"name": str, "port!": int, "targetPort": PORT_REF, "protocol": str, "appProtocol": str}]}},
    ("v1", "ConfigMap"): {"data!": {"*": str}},
    ("v1", "PersistentVolumeClaim"): {
        "spec!": {"accessModes!": [str], "storageClassName": str,
                  "resources!": {"requests!": {"storage!": "quantity"}}}},
    ("autoscaling/v2", "HorizontalPodAutoscaler"): {
        "spec!": {"scaleTargetRef!": {"apiVersion!": str, "kind!": str, "name!": str},
                  "minReplicas": int, "maxReplicas!": int,
                  "metrics": [{"type!": str, "resource": {"name!": str, "target!": {
                      "type!": str, "averageUtilization": int, "averageValue": "quantity"}}}],
                  "behavior": {"scaleDown": {"stabilizationWindowSeconds": int},
                               "scaleUp": {"stabilizationWindowSeconds": int}}}},
    ("policy/v1", "PodDisruptionBudget"): {
        "spec!": {"minAvailable": PORT_REF, "maxUnavailable": PORT_REF, "selector!": SELECTOR}},
    ("networking.k8s.io/v1", "NetworkPolicy"): {
        "spec!": {"podSelector!": SELECTOR, "policyTypes": [str],
                  "ingress": [{"from": [{"podSelector": SELECTOR, "namespaceSelector": SELECTOR}],
                               "ports": [{"protocol": str, "port": PORT_REF}]}]}},
}


def check_value(value, schema, path, errors):
    if isinstance(schema, tuple):
        for alt in schema:
            trial = []
            check_value(value, alt, path, trial)
            if not trial:
                return
        errors.append("%s: %r is none of the allowed forms" % (path, value))
    elif schema in ("quantity", "cpu"):
        if isinstance(value, int) and schema == "cpu":
            return
        if not isinstance(value, str) or not QUANTITY.match(value):
            errors.append("%s: expected a quantity (e.g. 500m, 2, 512Mi), got %r" % (path, value))
    elif isinstance(schema, list):
        if not isinstance(value, list):
            errors.append("%s: expected a list, got %s" % (path, type(value).__name__))
            return
        for i, item in enumerate(value):
            check_value(item, schema[0], "%s[%d]" % (path, i), errors)
    elif isinstance(schema, dict):
        if not isinstance(value, dict):
            errors.append("%s: expected a mapping, got %s" % (path, type(value).__name__))
            return
        keys = {k.rstrip("!"): s for k, s in schema.items()}
        for k in schema:
            if k.endswith("!") and k[:-1] not in value:
                errors.append("%s: required field '%s' is missing" % (path, k[:-1]))
        for k, v in value.items():
            if k in keys:
                check_value(v, keys[k], "%s.%s" % (path, k), errors)
            elif "*" in keys:
                check_value(v, keys["*"], "%s.%s" % (path, k), errors)
            else:
                errors.append("%s: unknown field '%s'" % (path, k))
    elif schema is int:
        if not isinstance(value, int) or isinstance(value, bool):
            errors.append("%s: expected an integer, got %r" % (path, value))
    elif not isinstance(value, schema):
        errors.append("%s: expected %s, got %r" % (path, schema.__name__, value))


def quantity(q):
    units = {"m": 1e-3, "k": 1e3, "M": 1e6, "G": 1e9, "T": 1e12, "Ki": 2 ** 10, "Mi": 2 ** 20, "Gi": 2 ** 30,
             "Ti": 2 ** 40}
    m = QUANTITY.match(str(q))
    return float(str(q)[:len(str(q)) - len(m.group(2) or "")]) * units.get(m.group(2) or "", 1)


def matches(selector, labels):
    return bool(selector) and all(labels.get(k) == v for k, v in selector.items())


def check_references(docs, errors):
    by_kind = {}
    for where, d in docs:
        by_kind.setdefault(d["kind"], []).append((where, d))
    names = {k: {d["metadata"]["name"] for _, d in v} for k, v in by_kind.items()}
    pods = []  # (where, labels, pod spec)
    for where, d in by_kind.get("Deployment", []):
        labels = d["spec"]["template"]["metadata"]["labels"]
        if not matches(d["spec"]["selector"]["matchLabels"], labels):
            errors.append("%s: the selector does not match the pod template's labels" % where)
        pods.append((where, labels, d["spec"]["template"]["spec"]))
    for where, labels, spec in pods:
        volumes = {v["name"]: v for v in spec.get("volumes", [])}
        pod_sc = spec.get("securityContext", {})
        for c in spec["containers"]:
            cw = "%s: container %s" % (where, c["name"])
            ports = {p.get("name"): p["containerPort"] for p in c.get("ports", [])}
            numbers = set(ports.values())
            for probe in ("startupProbe", "readinessProbe", "livenessProbe"):
                for kind, body in c.get(probe, {}).items():
                    if isinstance(body, dict) and "port" in body:
                        port = body["port"]
                        if (isinstance(port, int) and port not in numbers) or (isinstance(port, str) and port not in ports):
                            errors.append("%s: %s port %r is not a declared container port" % (cw, probe, port))
            if "readinessProbe" not in c or "livenessProbe" not in c:
                errors.append("%s: readiness and liveness probes are required" % cw)
            res = c.get("resources", {})
            if "requests" not in res or "limits" not in res:
                errors.append("%s: resource requests and limits are required" % cw)
            for r in ("cpu", "memory"):
                req, lim = res.get("requests", {}).get(r), res.get("limits", {}).get(r)
                if req is None or lim is None:
                    errors.append("%s: %s request and limit are required" % (cw, r))
                elif quantity(req) > quantity(lim):
                    errors.append("%s: %s request %s exceeds the limit %s" % (cw, r, req, lim))
            sc = c.get("securityContext", {})
            if not (pod_sc.get("runAsNonRoot") or sc.get("runAsNonRoot")):
                errors.append("%s: runAsNonRoot is not set" % cw)
            if sc.get("allowPrivilegeEscalation") is not False:
                errors.append("%s: allowPrivilegeEscalation must be false" % cw)
            if "ALL" not in sc.get("capabilities", {}).get("drop", []):
                errors.append("%s: capabilities must drop ALL" % cw)
            for vm in c.get("volumeMounts", []):
                if vm["name"] not in volumes:
                    errors.append("%s: volume mount '%s' names no volume" % (cw, vm["name"]))
        for v in volumes.values():
            claim = v.get("persistentVolumeClaim", {}).get("claimName")
            if claim and claim not in names.get("PersistentVolumeClaim", set()):
                errors.append("%s: volume '%s' claims '%s', which no file defines" % (where, v["name"], claim))
            cm = v.get("configMap", {}).get("name")
            if cm and cm not in names.get("ConfigMap", set()):
                errors.append("%s: volume '%s' uses ConfigMap '%s', which no file defines" % (where, v["name"], cm))
    for where, d in by_kind.get("Service", []):
        targets = [p for p in pods if matches(d["spec"]["selector"], p[1])]
        if not targets:
            errors.append("%s: the selector matches no pod template" % where)
        for p in d["spec"]["ports"]:
            t = p.get("targetPort", p["port"])
            for _, _, spec in targets:
                declared = {q.get("name"): q["containerPort"] for c in spec["containers"] for q in c.get("ports", [])}
                if t not in declared and t not in declared.values():
                    errors.append("%s: targetPort %r is not a port of the selected pods" % (where, t))
    for kind in ("PodDisruptionBudget",):
        for where, d in by_kind.get(kind, []):
            if not any(matches(d["spec"]["selector"]["matchLabels"], p[1]) for p in pods):
                errors.append("%s: the selector matches no pod template" % where)
    for where, d in by_kind.get("NetworkPolicy", []):
        if not any(matches(d["spec"]["podSelector"]["matchLabels"], p[1]) for p in pods):
            errors.append("%s: podSelector matches no pod template" % where)
        for rule in d["spec"].get("ingress", []):
            for peer in rule.get("from", []):
                sel = peer.get("podSelector", {}).get("matchLabels")
                if sel and not any(matches(sel, p[1]) for p in pods):
                    errors.append("%s: an ingress podSelector matches no pod template" % where)
    for where, d in by_kind.get("HorizontalPodAutoscaler", []):
        ref = d["spec"]["scaleTargetRef"]
        if ref["name"] not in names.get(ref["kind"], set()):
            errors.append("%s: scaleTargetRef %s/%s is defined in no file" % (where, ref["kind"], ref["name"]))
        if d["spec"].get("minReplicas", 1) > d["spec"]["maxReplicas"]:
            errors.append("%s: minReplicas exceeds maxReplicas" % where)
        if ref["kind"] == "Deployment":
            for dw, dep in by_kind.get("Deployment", []):
                if dep["metadata"]["name"] == ref["name"]:
                    for c in dep["spec"]["template"]["spec"]["containers"]:
                        if "cpu" not in c.get("resources", {}).get("requests", {}):
                            errors.append("%s: CPU autoscaling needs a CPU request in %s" % (where, dw))


def check_files(paths):
    errors, docs = [], []
    for path in paths:
        try:
            loaded = list(yaml.safe_load_all(open(path)))
        except yaml.YAMLError as e:
            errors.append("%s: not YAML: %s" % (path, e))
            continue
        for i, d in enumerate(loaded):
            if d is None:
                continue
            where = "%s[%d]" % (path, i)
            if not isinstance(d, dict) or "kind" not in d or "apiVersion" not in d:
                errors.append("%s: a document needs apiVersion and kind" % where)
                continue
            where = "%s %s/%s" % (path, d["kind"], (d.get("metadata") or {}).get("name", "?"))
            schema = SCHEMAS.get((d["apiVersion"], d["kind"]))
            if schema is None:
                errors.append("%s: %s %s is not among the checked kinds" % (where, d["apiVersion"], d["kind"]))
                continue
            full = dict(schema, **{"apiVersion!": str, "kind!": str, "metadata!": METADATA})
            before = len(errors)
            check_value(d, full, where, errors)
            if len(errors) == before:
                docs.append((where, d))
    if not errors:
        check_references(docs, errors)
    return errors, len(docs)


def main():
    errors, count = check_files(sys.argv[1:])
    for e in errors:
        print(e)
    if errors:
        sys.exit(1)
    print("%d Kubernetes objects in %d files pass the structural check" % (count, len(sys.argv) - 1))


if __name__ == "__main__":
    main()
