#!/usr/bin/env python3
"""Checks deploy/ against what the schedulers and copvk batch need (docs/batch.md).

kubectl cannot reach an API server here, so the Indexed Job manifests are checked against the
fields of the batch/v1 Job schema that the batch relies on: an Indexed Job whose pods run
`copvk batch` with COPVK_SHARD_COUNT equal to the completions, a restart policy a Job allows,
resources, and, for the GPU manifest, NVIDIA's graphics capability (the Vulkan ICD). The
sbatch script is checked for an array, requeueing and `copvk batch --list`.
Usage: check_deploy.py REPOSITORY_ROOT
"""
import pathlib
import re
import sys

import yaml

root = pathlib.Path(sys.argv[1])
problems = []


def check(condition, message):
    if not condition:
        problems.append(message)


def field(obj, path, kind):
    """obj at the dotted path, checked to be of `kind`; None (and a problem) otherwise."""
    for key in path.split("."):
        if not isinstance(obj, dict) or key not in obj:
            problems.append(f"missing {path}")
            return None
        obj = obj[key]
    if not isinstance(obj, kind):
        problems.append(f"{path}: expected {kind.__name__}, got {type(obj).__name__}")
        return None
    return obj


KNOWN_JOB_SPEC = {"completionMode", "completions", "parallelism", "backoffLimit",
                  "backoffLimitPerIndex", "maxFailedIndexes", "activeDeadlineSeconds",
                  "ttlSecondsAfterFinished", "template", "selector", "manualSelector",
                  "suspend", "podFailurePolicy", "podReplacementPolicy"}
KNOWN_CONTAINER = {"name", "image", "command", "args", "env", "resources", "volumeMounts",
                   "workingDir", "imagePullPolicy", "securityContext"}


def check_job(path, gpu):
    docs = list(yaml.safe_load_all(path.read_text()))
    check(len(docs) == 1, f"{path}: expected one document")
    job = docs[0]
    check(field(job, "apiVersion", str) == "batch/v1", f"{path}: apiVersion must be batch/v1")
    check(field(job, "kind", str) == "Job", f"{path}: kind must be Job")
    name = field(job, "metadata.name", str)
    check(name is not None and re.fullmatch(r"[a-z0-9]([-a-z0-9]*[a-z0-9])?", name or "") and
          len(name) <= 63, f"{path}: metadata.name must be a DNS-1123 label")
    spec = field(job, "spec", dict) or {}
    check(set(spec) <= KNOWN_JOB_SPEC, f"{path}: unknown spec fields {set(spec) - KNOWN_JOB_SPEC}")
    check(spec.get("completionMode") == "Indexed", f"{path}: spec.completionMode must be Indexed")
    completions = field(job, "spec.completions", int)
    parallelism = field(job, "spec.parallelism", int)
    check(completions and completions > 0, f"{path}: spec.completions must be positive")
    check(parallelism and 0 < parallelism <= (completions or 0),
          f"{path}: spec.parallelism must be in 1..completions")
    pod = field(job, "spec.template.spec", dict) or {}
    check(pod.get("restartPolicy") in ("OnFailure", "Never"),
          f"{path}: a Job's restartPolicy must be OnFailure or Never")
    containers = field(job, "spec.template.spec.containers", list) or []
    check(len(containers) == 1, f"{path}: expected one container")
    for c in containers:
        check(set(c) <= KNOWN_CONTAINER, f"{path}: unknown container fields {set(c) - KNOWN_CONTAINER}")
        command = c.get("command", [])
        check(all(isinstance(a, str) for a in command), f"{path}: command must be strings")
        check(command[:2] == ["copvk", "batch"], f"{path}: the container must run copvk batch")
        check("--list" in command and "-o" in command, f"{path}: copvk batch needs --list and -o")
        check("--shard" not in command, f"{path}: the shard comes from JOB_COMPLETION_INDEX")
        env = {e.get("name"): e.get("value") for e in c.get("env", [])}
        check(all(isinstance(v, str) for v in env.values()), f"{path}: env values must be strings")
        check(env.get("COPVK_SHARD_COUNT") == str(completions),
              f"{path}: COPVK_SHARD_COUNT must equal spec.completions ({completions})")
        limits = (c.get("resources") or {}).get("limits") or {}
        mounts = {m.get("name") for m in c.get("volumeMounts", [])}
        volumes = {v.get("name") for v in pod.get("volumes", [])}
        check(mounts <= volumes, f"{path}: volumeMounts name volumes that do not exist")
        if gpu:
            check(limits.get("nvidia.com/gpu") == 1, f"{path}: one nvidia.com/gpu per pod")
            check("graphics" in env.get("NVIDIA_DRIVER_CAPABILITIES", "").split(","),
                  f"{path}: NVIDIA_DRIVER_CAPABILITIES needs graphics for the Vulkan ICD")
        else:
            check("nvidia.com/gpu" not in limits, f"{path}: the CPU Job asks for no GPU")


check_job(root / "deploy/k8s/copvk-batch-cpu.yaml", gpu=False)
check_job(root / "deploy/k8s/copvk-batch-gpu.yaml", gpu=True)

sbatch = (root / "deploy/slurm/copvk_batch.sbatch").read_text()
directives = re.findall(r"^#SBATCH\s+(\S+)", sbatch, re.M)
check(any(d.startswith("--array=") for d in directives), "sbatch: no --array")
check("--requeue" in directives, "sbatch: no --requeue")
check(re.search(r'batch --list "\$list" -o "\$out"', sbatch), "sbatch: does not run copvk batch --list")
check("--shard" not in sbatch, "sbatch: the shard comes from SLURM_ARRAY_TASK_*")

container = (root / "deploy/Containerfile").read_text()
check(all(line.split()[1].startswith("debian:12") for line in container.splitlines()
          if line.startswith("FROM")), "Containerfile: every stage must be Debian 12")
check("scripts/setup.sh" in container, "Containerfile: must install through scripts/setup.sh")

for p in problems:
    print("deploy:", p)
sys.exit(1 if problems else 0)
