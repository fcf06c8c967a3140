"""How the engine's kernels are compiled.

Floating-point errors follow numpy (a division by zero gives inf rather than
raising), so that the predictions can be written without branches. Compiled
code is cached on disk: only the first run pays for compilation.
"""

from numba import carray, njit, types
from numba.extending import intrinsic

kernel = njit(cache=True, error_model="numpy")
inline_kernel = njit(cache=True, error_model="numpy", inline="always")


@intrinsic
def _pointer_to(typingctx, address, like):
    """The integer `address` as a pointer to elements of the array type of `like`."""
    pointer = types.CPointer(like.dtype)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], context.get_value_type(pointer))

    return pointer(address, like), codegen


@inline_kernel
def unowned(array):
    """A view of `array` that Numba does not reference-count.

    Every array handed to an inlined kernel is reference-counted with an
    atomic instruction on the way in and out; in the event loop that cost
    a quarter of the run time. Views without an owner skip it. The caller
    keeps the array itself alive for as long as the view is used.
    """
    return carray(_pointer_to(array.ctypes.data, array), array.shape)
