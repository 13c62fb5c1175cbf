"""The ``zoopraxis`` command line.

The work is many small linear-algebra problems (thin-plate-spline fits of ~100 points,
B-spline regressions); a multi-threaded BLAS only spins on those, and on a busy machine a
111 x 111 solve took 33 ms instead of 0.1 ms. The command line therefore runs BLAS on one
thread unless the user sets the usual variables; this must happen before NumPy loads.
"""

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
