# For dask workers that run drcore: `DASK_CONFIG=deploy/dask dask worker tcp://scheduler:8786`
# (or copy into ~/.config/dask/). distributed starts workers with MALLOC_TRIM_THRESHOLD_=65536,
# which turns off glibc's adaptive mmap threshold: every temporary array of drcore's kernel is
# then mapped and unmapped afresh, and an evaluation is 4-5 times slower than in process.
distributed:
  nanny:
    pre-spawn-environ:
      MALLOC_TRIM_THRESHOLD_: null
