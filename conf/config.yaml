# lfd: one pipeline, load -> resample -> align -> metrics, over every group of the dataset.
#   lfd                                   # LASA, spatial sampling, the soft-DTW barycenter: the default skill
#   lfd dataset=autolab resample=time align=dba
#   lfd -m experiment=t2                  # a paper comparison, as a sweep (joblib launcher)
defaults:
  - _self_
  - dataset: lasa
  - resample: ss_skill    # the default skill: the most accurate across docs/skill_accuracy.md's families
  - align: softdtw_skill
  - metrics: alignment
  - pipeline: null
  - t2_inputs: common   # T2's input per method: common, or paper (conf/t2_inputs/)
  - experiment: null
  - optional t2_method_input@_global_: ${t2_inputs}/${align}_${resample}   # that reading's setting for this method
  - override hydra/launcher: local
  - override hydra/job_logging: lfd   # Hydra's default, its console lines whole beside progress bars (conf/hydra/job_logging/lfd.yaml)

# set by the experiment presets; a column of every metrics row, read by lfd-report
experiment_id: null
# the pipeline's name in tables (e.g. "SS/GMR"); null: "<TIME|SS>/<METHOD>"
label: null
# extra _target_ prefixes allowed besides lfd. (your own stages: ["my_lab.stages."])
allowed_targets: []
# true: finish the run (or sweep) in hydra.run.dir (hydra.sweep.dir): only the groups and jobs not yet done
resume: false

runner:
  n_jobs: 1        # groups in parallel processes (keep 1 when the launcher already runs jobs in parallel)
  threads: null    # cap BLAS/OpenMP/torch threads per process (1 in parallel sweeps on few cores)
  progress: true
  figures: true    # figures/barycenters.png of every run (false: none; lfd-report draws its own from groups/)

hydra:
  help:   # lfd --help (Hydra's own options: lfd --hydra-help)
    app_name: lfd
    header: |-
      lfd: learning from demonstration with arc-length spatial sampling. One pipeline, load -> resample -> align ->
      metrics, over every group of a dataset, each stage chosen by group=option and set by key=value.
        lfd                                          LASA, the default skill (docs/skill_accuracy.md)
        lfd dataset=autolab resample=time align=dba  one group of each stage chosen
        lfd -m experiment=t2                         a comparison of the paper, as a sweep
        lfd-report FOLDER                            the report of a run or a sweep
    footer: |-
      Exit codes: 0 all groups succeeded, 1 some failed, 2 a wrong value or input (nothing was run), 3 a bug,
      130 / 143 interrupted. Hydra's own options: lfd --hydra-help.
  job:
    chdir: false
  callbacks:
    run_guard:    # refuses a folder holding a run (resume=true finishes it); notes what an interrupt must say
      _target_: lfd.cli.RunGuard
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S-%f}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S-%f}
    subdir: ${hydra.job.num}
