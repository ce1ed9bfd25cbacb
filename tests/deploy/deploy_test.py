#!/usr/bin/env python3
"""Static checks of docker/ (Docker and Kubernetes do not run on the test machines).

usage: deploy_test.py TPPS_BINARY SOURCE_DIR

- docker/Dockerfile is multi-stage on debian:bookworm and installs build packages only through
  scripts/install-deps.sh + scripts/packages.txt (the single package list);
- every YAML file under docker/ parses, and holds what README.md ("Running at scale") promises (replicas behind
  nginx; Deployment probes on /healthz, Service, HPA, Indexed Job with --shard I/N, N = completions);
- every flag a tpps command line in the Dockerfile or the YAML passes exists in
  `tpps serve --help` / `tpps batch --help` of the built binary;
- docker/runtime-packages.sh derives a runtime package list from the binary that includes Mesa's
  software EGL.
"""
import json
import pathlib
import re
import shlex
import subprocess
import sys

import yaml  # python3-yaml (scripts/packages.txt)

failures = []


def check(cond, message):
    if not cond:
        failures.append(message)
    return cond


def help_flags(tpps, sub):
    out = subprocess.run([tpps, sub, "--help"], capture_output=True, text=True, timeout=60)
    if out.returncode != 0:
        failures.append(f"`tpps {sub} --help` exited {out.returncode}: {out.stderr.strip()}")
        return set()
    return set(re.findall(r"(?:^|[\s,])(--?[A-Za-z][\w-]*)", out.stdout))


def tpps_invocations(argv, where):
    """Yields (subcommand, args, where) for each tpps command line in argv (a list)."""
    if not argv:
        return
    if argv[0] in ("/bin/sh", "sh", "/bin/bash", "bash") and len(argv) >= 3 and argv[1] == "-c":
        for part in re.split(r"&&|\|\||;|\n", argv[2]):
            words = shlex.split(part)
            while words and words[0] in ("exec", "env"):
                words = words[1:]
            if words and pathlib.PurePath(words[0]).name == "tpps":
                yield from tpps_invocations(words[1:], where)
        return
    if pathlib.PurePath(argv[0]).name == "tpps":
        argv = argv[1:]
    if argv and not argv[0].startswith("-"):
        yield argv[0], argv[1:], where


def check_flags(invocations, flags):
    seen = 0
    for sub, args, where in invocations:
        seen += 1
        if not check(sub in flags, f"{where}: tpps subcommand '{sub}' is not checked here (serve, batch)"):
            continue
        for a in args:
            if a.startswith("-") and not re.fullmatch(r"-?\d.*", a):
                name = a.split("=", 1)[0]
                check(name in flags[sub], f"{where}: `tpps {sub}` has no flag {name} (see tpps {sub} --help)")
    return seen


def dockerfile_checks(root, flags):
    text = (root / "docker/Dockerfile").read_text()
    lines = [l for l in re.sub(r"\\\n", " ", text).splitlines() if l.strip() and not l.lstrip().startswith("#")]
    stages, current = [], None
    for line in lines:
        m = re.match(r"FROM\s+(\S+)(?:\s+AS\s+(\S+))?", line, re.I)
        if m:
            current = {"image": m.group(1), "name": m.group(2), "lines": []}
            stages.append(current)
        elif current is not None:
            current["lines"].append(line)
    check(len(stages) >= 2, "Dockerfile: expected a multi-stage build")
    check(all(s["image"].startswith("debian:bookworm") for s in stages),
          f"Dockerfile: every stage should be debian:bookworm*, got {[s['image'] for s in stages]}")
    if not stages:
        return []
    build = stages[0]["lines"]
    copies = " ".join(l for l in build if l.upper().startswith("COPY"))
    check("scripts/install-deps.sh" in copies and "scripts/packages.txt" in copies,
          "Dockerfile build stage: must COPY scripts/install-deps.sh and scripts/packages.txt")
    runs = [l for l in build if l.upper().startswith("RUN")]
    check(any("install-deps.sh" in l for l in runs), "Dockerfile build stage: must RUN scripts/install-deps.sh")
    for l in runs:
        check(not re.search(r"apt(-get)?\s+install", l),
              f"Dockerfile build stage installs packages outside scripts/packages.txt: {l.strip()}")
    runtime = stages[-1]["lines"]
    check(any("runtime-packages" in l for l in runtime),
          "Dockerfile runtime stage: packages should come from the derived runtime-packages list")
    check(any("10_nvidia.json" in l for l in runtime), "Dockerfile: NVIDIA EGL vendor file missing")
    check(any("NVIDIA_DRIVER_CAPABILITIES" in l and "graphics" in l for l in runtime),
          "Dockerfile: NVIDIA_DRIVER_CAPABILITIES=graphics,... missing")

    def exec_form(keyword):
        found = [l for l in runtime if l.upper().startswith(keyword + " ")]
        if not found:
            return []
        body = found[-1][len(keyword):].strip()
        try:
            return json.loads(body)
        except json.JSONDecodeError:
            return shlex.split(body)

    argv = exec_form("ENTRYPOINT") + exec_form("CMD")
    check(argv[:2] == ["tpps", "serve"], f"Dockerfile: the default command should be `tpps serve`, got {argv}")
    check("0.0.0.0" in argv and "8080" in argv, f"Dockerfile: should serve on 0.0.0.0:8080, got {argv}")
    return list(tpps_invocations(argv, "docker/Dockerfile CMD"))


def yaml_checks(root):
    docs = {}
    for path in sorted((root / "docker").rglob("*.y*ml")):
        rel = path.relative_to(root)
        try:
            docs[str(rel)] = [d for d in yaml.safe_load_all(path.read_text()) if d is not None]
        except yaml.YAMLError as e:
            failures.append(f"{rel}: does not parse: {e}")
    check(len(docs) >= 5, f"expected compose.yaml and 4 k8s files under docker/, found {sorted(docs)}")
    return docs


def compose_checks(root, docs):
    invocations = []
    compose = (docs.get("docker/compose.yaml") or [None])[0]
    if not check(isinstance(compose, dict), "docker/compose.yaml missing or empty"):
        return invocations
    services = compose.get("services", {})
    tpps = services.get("tpps", {})
    check((tpps.get("deploy", {}).get("replicas") or 1) > 1, "compose: tpps should run several replicas")
    check("nginx" in services, "compose: an nginx service should front the replicas")
    check("ports" not in tpps, "compose: replicas must not publish host ports (nginx does)")
    build = tpps.get("build", {})
    check(build.get("dockerfile") == "docker/Dockerfile", "compose: tpps should build docker/Dockerfile")
    if isinstance(build.get("context"), str):
        check((root / "docker" / build["context"] / "scripts/packages.txt").exists(),
              "compose: build context should be the repository root")
    mounts = " ".join(services.get("nginx", {}).get("volumes", []))
    check("nginx.conf" in mounts, "compose: nginx should mount docker/nginx.conf")
    cmd = tpps.get("command")
    if isinstance(cmd, str):
        cmd = shlex.split(cmd)
    if check(isinstance(cmd, list) and cmd, "compose: tpps needs an explicit command"):
        invocations += tpps_invocations(cmd, "docker/compose.yaml services.tpps.command")
        port = cmd[cmd.index("--port") + 1] if "--port" in cmd else "8080"
        conf = (root / "docker/nginx.conf").read_text()
        check(re.search(rf"server\s+tpps:{port}\b", conf),
              f"nginx.conf: the upstream should point at tpps:{port}")
        # Slow-client and header limits at the edge too (tpps serve has its own: api.md).
        for directive in ["client_header_timeout", "client_body_timeout", "large_client_header_buffers",
                          "limit_conn_zone", "limit_conn "]:
            check(directive in conf, f"nginx.conf: {directive.strip()} should bound slow or hostile clients")
    return invocations


def k8s_checks(docs):
    invocations = []
    by_kind = {}
    for name, items in docs.items():
        if not name.startswith("docker/k8s/"):
            continue
        for d in items:
            check(isinstance(d, dict) and "apiVersion" in d and "kind" in d,
                  f"{name}: every document needs apiVersion and kind")
            if isinstance(d, dict):
                by_kind.setdefault(d.get("kind"), []).append((name, d))
    for kind in ("Deployment", "Service", "HorizontalPodAutoscaler", "Job"):
        check(kind in by_kind, f"docker/k8s: no {kind}")
    for name, d in by_kind.get("Deployment", []):
        for c in d["spec"]["template"]["spec"]["containers"]:
            for probe in ("readinessProbe", "livenessProbe"):
                path = c.get(probe, {}).get("httpGet", {}).get("path")
                check(path == "/healthz", f"{name}: {probe} should GET /healthz, got {path}")
            invocations += tpps_invocations(c.get("command", ["tpps"]) + c.get("args", []),
                                            f"{name} container {c['name']}")
    for name, d in by_kind.get("HorizontalPodAutoscaler", []):
        target = d["spec"]["scaleTargetRef"]
        check(target.get("kind") == "Deployment", f"{name}: should scale the Deployment")
    for name, d in by_kind.get("Job", []):
        spec = d["spec"]
        check(spec.get("completionMode") == "Indexed", f"{name}: should be an Indexed Job")
        for c in spec["template"]["spec"]["containers"]:
            argv = c.get("command", ["tpps"]) + c.get("args", [])
            found = list(tpps_invocations(argv, f"{name} container {c['name']}"))
            invocations += found
            for sub, args, where in found:
                check(sub == "batch", f"{where}: expected `tpps batch`, got {sub}")
                shard = args[args.index("--shard") + 1] if "--shard" in args else None
                m = re.fullmatch(r"\$\{?JOB_COMPLETION_INDEX\}?/(\d+)", shard or "")
                if check(m, f"{where}: expected --shard $JOB_COMPLETION_INDEX/N, got {shard}"):
                    check(int(m.group(1)) == spec.get("completions"),
                          f"{where}: --shard N ({m.group(1)}) must equal completions ({spec.get('completions')})")
    return invocations


def runtime_package_checks(root, tpps):
    out = subprocess.run([str(root / "docker/runtime-packages.sh"), tpps], capture_output=True, text=True, timeout=300)
    if not check(out.returncode == 0, f"runtime-packages.sh failed: {out.stderr.strip()}"):
        return
    pkgs = out.stdout.split()
    for p in ("libegl-mesa0", "libgl1-mesa-dri", "libegl1", "libopenimageio2.4"):
        check(p in pkgs, f"runtime-packages.sh: {p} missing from the derived list")
    check(not any(p.endswith("-dev") for p in pkgs), "runtime-packages.sh: a -dev package in the runtime list")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    tpps, root = sys.argv[1], pathlib.Path(sys.argv[2]).resolve()
    flags = {sub: help_flags(tpps, sub) for sub in ("serve", "batch")}
    invocations = dockerfile_checks(root, flags)
    docs = yaml_checks(root)
    invocations += compose_checks(root, docs)
    invocations += k8s_checks(docs)
    n = check_flags(invocations, flags)
    check(n >= 4, f"expected tpps command lines in the Dockerfile, compose, Deployment and Job; found {n}")
    runtime_package_checks(root, tpps)
    for f in failures:
        print("FAIL:", f)
    print(f"deploy: {n} tpps command lines checked against --help, {len(docs)} YAML files parsed, "
          f"{len(failures)} failures")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
