#!/usr/bin/env python3
"""Validates Kubernetes manifests offline.

Usage: check_k8s.py SCHEMA.json MANIFEST.yaml...

Each document is validated with jsonschema against the definition of its kind in SCHEMA.json
(a closed subset of the Kubernetes API: misspelt or unknown fields are errors), then the
cross-references a schema cannot express are checked: selectors match the pod labels, Service
target ports and gRPC probe ports name container ports, every volume mount names a volume or a
volume claim template, ConfigMaps and claims referred to are defined in the same files, resource
requests do not exceed limits, an Indexed Job has restartPolicy Never or OnFailure, and the
graindemd readiness probe asks for graindem.v1.Jobs (gRPC) or /readyz (HTTP), and a graindemd
on 0.0.0.0 has TLS and a token. Secrets are made outside these files (deploy/k8s/make-secrets.sh). Prints one line per problem; exit 1 if any.
"""
import json
import re
import sys

import jsonschema
import yaml

UNITS = {"": 1, "m": 1e-3, "k": 1e3, "M": 1e6, "G": 1e9, "T": 1e12,
         "Ki": 2**10, "Mi": 2**20, "Gi": 2**30, "Ti": 2**40}


def quantity(q):
    m = re.fullmatch(r"([0-9.]+)([a-zA-Z]*)", str(q))
    return float(m.group(1)) * UNITS[m.group(2)]


def pod_checks(where, template, problems, configmaps, claims, claim_templates=()):
    spec = template["spec"]
    labels = template.get("metadata", {}).get("labels", {})
    volumes = {v["name"]: v for v in spec.get("volumes", [])}
    for v in volumes.values():
        if "configMap" in v and v["configMap"]["name"] not in configmaps:
            problems.append(f"{where}: volume {v['name']} uses ConfigMap {v['configMap']['name']}, not defined")
        if "persistentVolumeClaim" in v and v["persistentVolumeClaim"]["claimName"] not in claims:
            problems.append(f"{where}: volume {v['name']} uses claim "
                            f"{v['persistentVolumeClaim']['claimName']}, not defined")
    ports = {}
    for c in spec["containers"]:
        for p in c.get("ports", []):
            ports[p.get("name", str(p["containerPort"]))] = p["containerPort"]
        for m in c.get("volumeMounts", []):
            if m["name"] not in volumes and m["name"] not in claim_templates:
                problems.append(f"{where}: container {c['name']} mounts {m['name']}, which is no volume")
        res = c.get("resources", {})
        for r, req in res.get("requests", {}).items():
            lim = res.get("limits", {}).get(r)
            if lim is not None and quantity(req) > quantity(lim):
                problems.append(f"{where}: {c['name']} requests {r} {req} above its limit {lim}")
        for probe in ("livenessProbe", "readinessProbe", "startupProbe"):
            g = c.get(probe, {}).get("grpc")
            if g and g["port"] not in ports.values():
                problems.append(f"{where}: {probe} port {g['port']} is no container port")
        if c.get("readinessProbe", {}).get("grpc", {}).get("service", "graindem.v1.Jobs") != "graindem.v1.Jobs":
            problems.append(f"{where}: readiness must ask graindem.v1.Jobs (accepting jobs)")
        if c.get("readinessProbe", {}).get("httpGet", {}).get("path", "/readyz") != "/readyz":
            problems.append(f"{where}: an HTTP readiness probe must ask /readyz (accepting jobs)")
        for probe in ("livenessProbe", "readinessProbe", "startupProbe"):
            h = c.get(probe, {}).get("httpGet")
            if h and h["port"] not in ports and h["port"] not in ports.values():
                problems.append(f"{where}: {probe} port {h['port']} is no container port")
        # Secure by default: graindemd on every interface needs TLS and a token.
        args = c.get("args", [])
        if "graindemd" in c["name"] and any(a.startswith("0.0.0.0") for a in args):
            for flag in ("--tls-cert", "--tls-key", "--token-file"):
                if flag not in args and "--allow-insecure" not in args:
                    problems.append(f"{where}: {c['name']} listens on 0.0.0.0 without {flag}")
    return labels, ports


def main():
    schema = json.load(open(sys.argv[1], encoding="utf-8"))
    docs = []
    for path in sys.argv[2:]:
        with open(path, encoding="utf-8") as f:
            for k, d in enumerate(yaml.safe_load_all(f)):
                if d is not None:
                    docs.append((f"{path}[{k}]", d))
    problems = []
    for where, d in docs:
        kind = d.get("kind") if isinstance(d, dict) else None
        if kind not in schema["definitions"] or kind[0].islower():
            problems.append(f"{where}: kind {kind!r} is not in the schema")
            continue
        sub = dict(schema, **{"$ref": f"#/definitions/{kind}"})
        for e in sorted(jsonschema.Draft7Validator(sub).iter_errors(d), key=lambda e: list(e.path)):
            problems.append(f"{where} ({kind} {d.get('metadata', {}).get('name')}): "
                            f"{'/'.join(str(p) for p in e.path) or '(top)'}: {e.message}")
    if problems:
        print("\n".join(problems))
        return 1

    by_kind = {}
    for where, d in docs:
        by_kind.setdefault(d["kind"], []).append((where, d))
    configmaps = {d["metadata"]["name"] for _, d in by_kind.get("ConfigMap", [])}
    claims = {d["metadata"]["name"] for _, d in by_kind.get("PersistentVolumeClaim", [])}
    pod_labels = []
    for where, d in by_kind.get("StatefulSet", []):
        s = d["spec"]
        templates = [t["metadata"]["name"] for t in s.get("volumeClaimTemplates", [])]
        labels, ports = pod_checks(where, s["template"], problems, configmaps, claims, templates)
        pod_labels.append((labels, ports))
        if any(labels.get(k) != v for k, v in s["selector"]["matchLabels"].items()):
            problems.append(f"{where}: selector {s['selector']['matchLabels']} does not match pod labels {labels}")
        if s["serviceName"] not in {x["metadata"]["name"] for _, x in by_kind.get("Service", [])}:
            problems.append(f"{where}: serviceName {s['serviceName']} is no Service here")
        if s.get("replicas", 1) > 1:
            problems.append(f"{where}: graindemd owns its data directory: replicas must be 1")
        if not templates:
            problems.append(f"{where}: no volumeClaimTemplates for the data directory")
    for where, d in by_kind.get("Job", []):
        s = d["spec"]
        pod_checks(where, s["template"], problems, configmaps, claims)
        if s.get("completionMode") == "Indexed":
            if s["template"]["spec"].get("restartPolicy") not in ("Never", "OnFailure"):
                problems.append(f"{where}: an Indexed Job needs restartPolicy Never or OnFailure")
            if "completions" not in s:
                problems.append(f"{where}: an Indexed Job needs completions")
    for where, d in by_kind.get("Service", []):
        sel = d["spec"]["selector"]
        match = [p for l, p in pod_labels if all(l.get(k) == v for k, v in sel.items())]
        if not match:
            problems.append(f"{where}: selector {sel} matches no pod template here")
            continue
        for p in d["spec"]["ports"]:
            t = p.get("targetPort", p["port"])
            if not any((t in ports) if isinstance(t, str) else (t in ports.values()) for ports in match):
                problems.append(f"{where}: targetPort {t} is no container port of the selected pods")
    for p in problems:
        print(p)
    if not problems:
        print(f"k8s: OK ({len(docs)} documents: "
              + ", ".join(f"{len(v)} {k}" for k, v in sorted(by_kind.items())) + ")")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
