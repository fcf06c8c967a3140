"""How the engine's kernels are compiled.

Floating-point errors follow numpy (a division by zero gives inf rather than
raising), so that the predictions can be written without branches. Compiled
code is cached on disk: only the first run pays for compilation.
"""

from numba import njit

kernel = njit(cache=True, error_model="numpy")
inline_kernel = njit(cache=True, error_model="numpy", inline="always")
