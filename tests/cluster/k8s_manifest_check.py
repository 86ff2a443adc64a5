"""Checks scripts/cluster/k8s-generate.yaml and scripts/cluster/Dockerfile.

Schema: every document is read into the Kubernetes API's own models
(Debian's python3-kubernetes, API 1.22): an unknown field, a value of the
wrong type or a missing required field is an error naming its path. Then
the fields the cluster run depends on (docs/cluster.md): an Indexed Job
whose pods take their shard from JOB_COMPLETION_INDEX, completions equal to
the shard count, a merge Job that waits for the same shards on the same
volume, scripts and scenes that exist in the image, and an image built on
Debian 12 by scripts/install-deps.sh.

    python3 k8s_manifest_check.py REPO              check the shipped files
    python3 k8s_manifest_check.py REPO --self-test  and that broken copies fail
Exit 0 when every check passes; 1 with one line per error otherwise; 77
(skipped) without python3-kubernetes.
"""
import copy
import os
import re
import sys

try:
    import kubernetes
    import kubernetes.client as k8s
    import yaml
except ImportError as e:  # 77: skipped (ctest's SKIP_RETURN_CODE)
    print(f"k8s_manifest_check: {e}: python3-kubernetes is not installed "
          "(scripts/install-deps.sh --cluster installs it); skipped")
    sys.exit(77)

MODELS = {("v1", "PersistentVolumeClaim"): "V1PersistentVolumeClaim",
          ("batch/v1", "Job"): "V1Job"}
PRIMITIVES = {"str": str, "int": int, "bool": bool, "float": (int, float)}


def check_schema(value, type_name, path, errors):
    """Value against the client model type_name ('V1Job', 'list[V1Container]', ...)."""
    if type_name in PRIMITIVES:
        ok = isinstance(value, PRIMITIVES[type_name]) and not (type_name == "int" and isinstance(value, bool))
        if not ok:
            errors.append(f"{path}: {value!r} is not {type_name}")
        return
    if type_name == "object":
        return
    m = re.fullmatch(r"list\[(.+)\]", type_name)
    if m:
        if not isinstance(value, list):
            errors.append(f"{path}: expected a list")
            return
        for i, item in enumerate(value):
            check_schema(item, m.group(1), f"{path}[{i}]", errors)
        return
    m = re.fullmatch(r"dict\(str, (.+)\)", type_name)
    if m:
        if not isinstance(value, dict):
            errors.append(f"{path}: expected a map")
            return
        for key, item in value.items():
            check_schema(item, m.group(1), f"{path}.{key}", errors)
        return
    model = getattr(k8s, type_name)
    if not isinstance(value, dict):
        errors.append(f"{path}: expected an object ({type_name})")
        return
    by_json_name = {json_name: name for name, json_name in model.attribute_map.items()}
    for key, item in value.items():
        if key not in by_json_name:
            errors.append(f"{path}.{key}: no such field in {type_name}")
            continue
        check_schema(item, model.openapi_types[by_json_name[key]], f"{path}.{key}", errors)
    # Required fields: the model's constructor refuses None for them.
    try:
        model(**{name: True for name, json_name in model.attribute_map.items() if json_name in value})
    except ValueError as e:
        errors.append(f"{path}: {e}")
    except TypeError:
        pass


def env_of(container):
    return {e["name"]: e.get("value") for e in container.get("env", [])}


def volume_claims(pod_spec):
    return {v["name"]: v.get("persistentVolumeClaim", {}).get("claimName") for v in pod_spec.get("volumes", [])}


def mounts(container, claims):
    return {claims.get(m["name"]): m["mountPath"] for m in container.get("volumeMounts", [])}


def check_manifest(docs, repo, errors):
    by_name = {}
    for i, doc in enumerate(docs):
        where = f"document {i + 1}"
        if not isinstance(doc, dict):
            errors.append(f"{where}: not a map")
            continue
        key = (doc.get("apiVersion"), doc.get("kind"))
        if key not in MODELS:
            errors.append(f"{where}: unexpected apiVersion/kind {key}")
            continue
        name = doc.get("metadata", {}).get("name", "?")
        check_schema(doc, MODELS[key], f"{doc['kind']}/{name}", errors)
        by_name[(doc["kind"], name)] = doc
    gen = by_name.get(("Job", "ldy-generate"))
    merge = by_name.get(("Job", "ldy-merge"))
    if gen is None or merge is None:
        errors.append("the Jobs ldy-generate and ldy-merge must both be there")
        return
    try:
        spec = gen["spec"]
        pod = spec["template"]["spec"]
        container = pod["containers"][0]
        env = env_of(container)
        if spec.get("completionMode") != "Indexed":
            errors.append("Job/ldy-generate: spec.completionMode must be Indexed")
        shards = int(env.get("LDY_SHARDS") or 0)
        if shards < 1 or spec.get("completions") != shards:
            errors.append(f"Job/ldy-generate: spec.completions ({spec.get('completions')}) must equal "
                          f"LDY_SHARDS ({env.get('LDY_SHARDS')})")
        if not 1 <= spec.get("parallelism", 1) <= spec.get("completions", 0):
            errors.append("Job/ldy-generate: spec.parallelism must be between 1 and spec.completions")
        if pod.get("restartPolicy") not in ("OnFailure", "Never"):
            errors.append("Job/ldy-generate: restartPolicy must be OnFailure or Never")
        command = " ".join(container.get("command", []) + container.get("args", []))
        if "$JOB_COMPLETION_INDEX" not in command:
            errors.append("Job/ldy-generate: the command must take the shard from $JOB_COMPLETION_INDEX")
        for var in ("LDY_SCENE", "LDY_SEED", "LDY_OUT", "LDY_SHARDS"):
            if env.get(var) in (None, ""):
                errors.append(f"Job/ldy-generate: env {var} is not set")
            elif f"${var}" not in command:
                errors.append(f"Job/ldy-generate: the command does not use ${var}")
        check_image_paths("Job/ldy-generate", command, env, repo, errors)
        gen_claims = volume_claims(pod)
        gen_mounts = mounts(container, gen_claims)
        if not any(env.get("LDY_OUT", "").startswith(p.rstrip("/") + "/") for p in gen_mounts.values()):
            errors.append("Job/ldy-generate: LDY_OUT is not on a mounted volume")

        mpod = merge["spec"]["template"]["spec"]
        mclaims = volume_claims(mpod)
        steps = [("initContainers", "wait-for-shards.sh"), ("containers", "merge-shards.sh")]
        for field, script in steps:
            found = [c for c in mpod.get(field, []) if script in " ".join(c.get("command", []) + c.get("args", []))]
            if not found:
                errors.append(f"Job/ldy-merge: no entry of {field} runs {script}")
                continue
            c = found[0]
            cenv = env_of(c)
            for var in ("LDY_OUT", "LDY_SHARDS"):
                if cenv.get(var) != env.get(var):
                    errors.append(f"Job/ldy-merge: {c['name']} has {var}={cenv.get(var)!r}, "
                                  f"ldy-generate has {env.get(var)!r}")
            cmounts = mounts(c, mclaims)
            for claim, path in gen_mounts.items():
                if cmounts.get(claim) != path:
                    errors.append(f"Job/ldy-merge: {c['name']} does not mount claim {claim} at {path}")
            check_image_paths(f"Job/ldy-merge: {c['name']}", " ".join(c.get("command", []) + c.get("args", [])),
                              cenv, repo, errors)
        for claim in gen_claims.values():
            if ("PersistentVolumeClaim", claim) not in by_name:
                errors.append(f"PersistentVolumeClaim {claim} is used but not defined")
            elif "ReadWriteMany" not in by_name[("PersistentVolumeClaim", claim)]["spec"].get("accessModes", []):
                errors.append(f"PersistentVolumeClaim/{claim}: the pods of many nodes share it: ReadWriteMany")
    except (KeyError, IndexError, TypeError, ValueError) as e:
        errors.append(f"the Jobs lack a field the run needs: {e!r}")


def check_image_paths(where, command, env, repo, errors):
    """Paths under /opt/ldy (the Dockerfile's copy of the repository) must exist."""
    for path in re.findall(r"/opt/ldy/[\w./-]+", command + " " + " ".join(v or "" for v in env.values())):
        local = os.path.join(repo, path[len("/opt/ldy/"):])
        if not os.path.exists(local):
            errors.append(f"{where}: {path} is not in the repository ({local})")
        elif local.endswith(".sh") and not os.access(local, os.X_OK):
            errors.append(f"{where}: {path} is not executable")


def check_dockerfile(text, errors):
    lines = [l.strip() for l in text.splitlines() if l.strip() and not l.strip().startswith("#")]
    if not lines or lines[0] != "FROM debian:bookworm":
        errors.append("Dockerfile: the first instruction must be FROM debian:bookworm")
    if "COPY . /opt/ldy" not in lines:
        errors.append("Dockerfile: the repository must be copied to /opt/ldy")
    joined = " ".join(lines)
    for needed in ("scripts/install-deps.sh", "-DLDY_NATIVE=OFF", "cmake --build build", "/usr/local/bin/ldy"):
        if needed not in joined:
            errors.append(f"Dockerfile: does not contain {needed}")


def check_all(docs, dockerfile, repo):
    errors = []
    check_manifest(docs, repo, errors)
    check_dockerfile(dockerfile, errors)
    return errors


def self_test(docs, dockerfile, repo):
    """Each broken copy must fail with the expected error."""
    def job(d, name):
        return next(x for x in d if x.get("metadata", {}).get("name") == name)

    def gen_container(d):
        return job(d, "ldy-generate")["spec"]["template"]["spec"]["containers"][0]

    cases = [
        ("unknown field", lambda d: job(d, "ldy-generate")["spec"].update(completionMod="Indexed"),
         "spec.completionMod: no such field in V1JobSpec"),
        ("wrong type", lambda d: job(d, "ldy-generate")["spec"].update(completions="16"),
         "spec.completions: '16' is not int"),
        ("missing required", lambda d: gen_container(d).pop("name"),
         "containers[0]: Invalid value for `name`"),
        ("not indexed", lambda d: job(d, "ldy-generate")["spec"].pop("completionMode"),
         "spec.completionMode must be Indexed"),
        ("completions", lambda d: job(d, "ldy-generate")["spec"].update(completions=15),
         "spec.completions (15) must equal LDY_SHARDS (16)"),
        ("index", lambda d: gen_container(d).update(args=[gen_container(d)["args"][0].replace(
            "$JOB_COMPLETION_INDEX", "0")]), "must take the shard from $JOB_COMPLETION_INDEX"),
        ("merge shards", lambda d: job(d, "ldy-merge")["spec"]["template"]["spec"]["containers"][0]["env"][1]
         .update(value="8"), "merge has LDY_SHARDS='8'"),
        ("script path", lambda d: gen_container(d).update(args=[gen_container(d)["args"][0].replace(
            "generate-shard.sh", "generate-shards.sh")]), "/opt/ldy/scripts/cluster/generate-shards.sh is not in"),
    ]
    failures = []
    if check_all(docs, dockerfile, repo):
        failures.append("the shipped files do not pass")
    for name, mutate, expected in cases:
        broken = copy.deepcopy(docs)
        mutate(broken)
        errors = check_all(broken, dockerfile, repo)
        if not any(expected in e for e in errors):
            failures.append(f"{name}: expected an error containing {expected!r}, got {errors}")
    errors = check_all(docs, dockerfile.replace("FROM debian:bookworm", "FROM ubuntu:22.04"), repo)
    if not any("FROM debian:bookworm" in e for e in errors):
        failures.append(f"Dockerfile base: expected an error, got {errors}")
    return failures, len(cases) + 1


def main(argv):
    repo = argv[1]
    manifest = os.path.join(repo, "scripts/cluster/k8s-generate.yaml")
    with open(manifest) as f:
        docs = [d for d in yaml.safe_load_all(f) if d is not None]
    with open(os.path.join(repo, "scripts/cluster/Dockerfile")) as f:
        dockerfile = f.read()
    errors = check_all(docs, dockerfile, repo)
    for e in errors:
        print(f"{manifest}: {e}")
    if errors:
        return 1
    print(f"k8s_manifest_check: {len(docs)} documents pass the API models of python3-kubernetes "
          f"{kubernetes.__version__} and the run's checks")
    if "--self-test" in argv:
        failures, n = self_test(docs, dockerfile, repo)
        for f in failures:
            print(f"self-test: {f}")
        if failures:
            return 1
        print(f"k8s_manifest_check: {n} broken copies each fail with the expected error")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
