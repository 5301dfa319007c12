"""What each kind of run asks of a Slurm node (workflow/Snakefile), by scale:
its time limit (runtime, minutes) and memory (mem_mb, MB); one CPU each
(cemcd runs one thread: solver.threads = 1).

The numbers are the longest CPU time measured per kind (OUT/timings.json:
small scale 372 s for a steady shear; paper scale 71,338 s for a
steady shear, 5,128 s for a yield test, 581 s for a sample) with a margin of
about 2, and memory well above cemcd's (~10 MB at 1,024 disks, ~60 MB at
10,000). A job that runs out of time is stopped by Slurm (SIGTERM: cemcd
checkpoints its step) and restarted by Snakemake (--restart-times in the
profile) with `attempt` times the time, from its checkpoint.
"""

# The kind (the rule of the workflow) of each study of studies.py; unknown studies are tests.
KIND_OF_STUDY = {
    "samples": "sample", "conv_sample": "sample",
    "k0": "test", "yield": "test", "surface": "test",
    "steady": "steady", "steady_rupture": "steady",
    "conv": "convergence", "conv_yield": "convergence",
}

# scale -> kind -> (runtime in minutes, memory in MB)
REQUESTS = {
    "small": {"sample": (30, 500), "test": (30, 500), "steady": (60, 500), "convergence": (30, 500)},
    "paper": {"sample": (120, 2000), "test": (240, 2000), "steady": (2 * 24 * 60, 2000), "convergence": (30, 1000)},
}
DEFAULT = (60, 1000)  # a scale not listed (a study written by hand)


def request(scale: str, kind: str, what: str, attempt: int = 1) -> int:
    """runtime (min, times the attempt) or mem_mb (MB) of a run of this kind."""
    runtime, mem_mb = REQUESTS.get(scale, {}).get(kind, DEFAULT)
    return runtime * max(1, attempt) if what == "runtime" else mem_mb
