"""A tiny study for the workflow's tests (test_workflow.py, test_slurm_study.py):
a 64-disk sample and three tests that start from it, written as a study
folder (OUT/study.json and OUT/cases/, the layout studies.write_cases
writes) and run by workflow/Snakefile with write_cases=false. ~1 s of CPU in
all with the real cemcd."""
import json
import subprocess
from pathlib import Path

from cemcd_build import CEMCD, ROOT

SNAKEFILE = ROOT / "workflow" / "Snakefile"
PROFILES = ROOT / "workflow" / "profiles"

SAMPLE = """[sample]
n = 64
seed = 3
[solver]
max_iter = 300
[[stage]]
kind = "aggregate"
step_fraction = 0.01
ke_ratio = 1e-2
max_time = 3.0
[[stage]]
kind = "densify"
step_fraction = 0.05
sigma_star = {sigma}
speed_tol = 1e-2
window_steps = 10
max_time = 20.0
[output]
checkpoint_every = 100
"""

TEST = """[sample]
from = "../runs/src"
[solver]
max_iter = 300
[[stage]]
kind = "confine"
sigma_star = {sigma}
step_fraction = 0.05
speed_tol = 1e-2
window_steps = 10
max_time = 5.0
{shear}[output]
checkpoint_every = 50
"""

SHEAR = """[[stage]]
kind = "shear"
sigma_star = {sigma}
gamma_max = 0.02
step_fraction = 0.002
"""

RUNS = [("src", "samples", []), ("k0_a", "k0", ["src"]), ("shear_b", "yield", ["src"]), ("shear_c", "yield", ["src"])]
# A run of some seconds (a shear to gamma 0.4, a checkpoint every 20 steps): the one the Slurm test re-queues.
LONG = ("shear_long", "steady", ["src"])


def case_text(name: str, sigma: float) -> str:
    if name == "src":
        return SAMPLE.format(sigma=sigma)
    shear = SHEAR.format(sigma=sigma) if name.startswith("shear") else ""
    if name == LONG[0]:
        return TEST.format(sigma=sigma, shear=shear.replace("gamma_max = 0.02", "gamma_max = 0.4")).replace(
            "checkpoint_every = 50", "checkpoint_every = 20")
    return TEST.format(sigma=sigma, shear=shear)


def write_study(out: Path, sigma: dict | None = None, long: bool = False) -> Path:
    """The study folder (cases with sigma* sigma[name], default 0.01 for src and 0.05 for the tests; with
    long, the LONG run too)."""
    sigma = sigma or {}
    runs = RUNS + [LONG] if long else RUNS
    (out / "cases").mkdir(parents=True, exist_ok=True)
    for name, _, _ in runs:
        text = case_text(name, sigma.get(name, 0.01 if name == "src" else 0.05))
        path = out / "cases" / f"{name}.toml"
        if not path.exists() or path.read_text() != text:
            path.write_text(text)
    manifest = {"scale": "tiny", "runs": [{"name": n, "study": s, "deps": d, "meta": {}} for n, s, d in runs]}
    (out / "study.json").write_text(json.dumps(manifest, indent=1) + "\n")
    return out


def snakemake(out: Path, profile: str = "local", extra=(), timeout: float = 600, env=None):
    """Runs the workflow on the tiny study; returns the CompletedProcess."""
    cmd = ["snakemake", "--snakefile", str(SNAKEFILE), "--profile", str(PROFILES / profile), "--directory", str(out),
           "--config", f"out={out}", f"cemcd={CEMCD}", "scale=tiny", "write_cases=false", "report=false",
           *extra]
    if profile == "local":
        cmd += ["--cores", "2"]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=str(ROOT), env=env)


def made(result) -> list[str]:
    """The runs a snakemake invocation made (from its log: 'wildcards: name=...')."""
    names = [line.split("name=")[1].strip() for line in (result.stdout + result.stderr).splitlines()
             if "wildcards: name=" in line]
    return sorted(set(names))
