# Runs on this machine (scripts/run_main.sh: --cores 2). A run is made again
# when its case file or a source's summary is newer than its results, or its
# sources changed (not when the workflow's code changes: a study of days is
# not remade for a comment).
rerun-triggers: [mtime, input]
keep-going: true
rerun-incomplete: true
printshellcmds: false
