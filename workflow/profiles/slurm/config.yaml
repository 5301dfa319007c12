# Runs each run of the study as a Slurm job (Snakemake 7's own Slurm
# executor: sbatch per job with --cpus-per-task = the rule's threads, --mem =
# its mem_mb, -t = its runtime in minutes; workflow/resources.py), from the
# login node: snakemake -s workflow/Snakefile --profile workflow/profiles/slurm
# --config scale=paper out=results/paper-study. docs/cluster.md.
slurm: true
jobs: 100                 # runs queued at once
restart-times: 3          # a job that fails (out of time: cemcd checkpointed) is submitted again and resumes
latency-wait: 60          # a shared file system may show a job's files late
max-status-checks-per-second: 1
rerun-triggers: [mtime, input]
rerun-incomplete: true
keep-going: true
# --requeue: a job preempted or whose node failed is put back in the queue by
# Slurm and continues from its checkpoint (run_one.py resumes).
# Add slurm_partition=NAME and slurm_account=NAME here for your cluster.
default-resources: ["slurm_extra='--requeue'"]
