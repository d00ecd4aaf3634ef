# A run's log: Hydra's default job logging (hydra/job_logging/default.yaml: the console and <job name>.log in the
# run's folder, the same format), with one change: the console handler is lfd._progress.LineHandler, which starts
# each record on a line of its own on a terminal (a sweep's progress bars share it; to a file or a pipe the text
# is unchanged). Hydra's own options still apply: hydra/job_logging=default, disabled, none or stdout.
version: 1
formatters:
  simple:
    format: '[%(asctime)s][%(name)s][%(levelname)s] - %(message)s'
handlers:
  console:
    class: lfd._progress.LineHandler
    formatter: simple
    stream: ext://sys.stdout
  file:
    class: logging.FileHandler
    formatter: simple
    filename: ${hydra.runtime.output_dir}/${hydra.job.name}.log
root:
  level: INFO
  handlers: [console, file]

disable_existing_loggers: false
