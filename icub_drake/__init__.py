"""icub_drake: "iCub, clean the table!" re-implemented in Python on Drake."""

import os as _os

# Every matrix here is small (4×4 TP-GMM blocks, 7-joint Jacobians): BLAS threads only contend. With a
# second busy process on this 2-core machine, multi-threaded OpenBLAS made a TP-GMM fit 25× slower
# (22 s against 0.9 s single-threaded). Effective only if numpy is imported after this package.
_os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

__version__ = "0.1.0"
