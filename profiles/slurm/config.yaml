# Workflow profile: run the jobs on SLURM through snakemake-executor-plugin-slurm.
#   replicate --workflow-profile profiles/slurm
# (tools/slurm-up.sh starts a single-node cluster on this machine for testing.)
executor: slurm
jobs: 8
latency-wait: 30
default-resources:
  slurm_partition: main
  runtime: 30
  mem_mb: 2000
  cpus_per_task: 1
# Poll sacct every 2 s (the plugin's defaults, 40 s then up to 180 s, suit busy clusters).
slurm-init-seconds-before-status-checks: 2
seconds-between-status-checks: 2
