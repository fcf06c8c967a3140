"""How the engine's kernels are compiled.

Floating-point errors follow numpy (a division by zero gives inf rather than
raising), so that the predictions can be written without branches. Compiled
code is cached on disk: only the first run pays for compilation.
"""

import hashlib
from pathlib import Path

import numpy as np
from llvmlite import binding as llvm, ir
from numba import carray, njit, types
from numba.core import caching
from numba.extending import intrinsic

ENGINE = Path(__file__).resolve().parent


def sources_digest(folder=ENGINE):
    """A digest of every Python source in `folder`."""
    digest = hashlib.sha256()
    for path in sorted(folder.glob("*.py")):
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()


class EngineSources:
    """Numba tells a cached kernel is stale from its own file alone, but the
    event loop in engine.py has predict.py, cells.py, queue.py... compiled into
    it: after an edit there, the cached loop would run the old code. So every
    kernel of the engine is stamped with a digest of all the engine's sources,
    and any edit to any of them recompiles them all."""

    digest = sources_digest()

    @classmethod
    def from_function(cls, py_func, py_file):
        if Path(py_file).resolve().parent != ENGINE:
            return None
        return super().from_function(py_func, py_file)

    def get_source_stamp(self):
        return self.digest


# Tried before Numba's own, in Numba's order: a NUMBA_CACHE_DIR if set, the
# package's __pycache__, else the user's cache directory.
caching.CacheImpl._locator_classes[:0] = [
    type(f"Engine{base.__name__}", (EngineSources, base), {})
    for base in (caching.UserProvidedCacheLocator, caching.InTreeCacheLocator, caching.UserWideCacheLocator)
]

kernel = njit(cache=True, error_model="numpy", nogil=True)
# The event loop's steps (predict, collide, cross a cell...) must end up inside
# the loop: called as functions, they cost 27 % of its speed. Numba's own
# inlining (inline="always") copies each callee's IR into every caller and
# types it again there, which made compiling one kind of loop take 12 s; LLVM
# inlines the compiled steps instead (Numba links them in before its last
# optimization, for this) at no cost in speed (benchmarks/compare.py: 0.98-0.99)
# with each step compiled once, in 7.7 s (22 December 2026, 2-core Xeon). Its
# threshold is raised past the size of any step, so that every one is inlined
# as inline="always" did. A process-wide LLVM setting: kernels compiled beside
# gasviz's are inlined more freely too.
llvm.set_option("", "--inline-threshold=100000")
inline_kernel = njit(cache=True, error_model="numpy")  # also a kernel too short to be worth letting the GIL go
# Tiny helpers typed for many argument types (unowned: one per kind of array)
# stay with Numba's inlining, which costs them nothing: compiled apart, each
# type would be a kernel of its own to compile.
ir_inline_kernel = njit(cache=True, error_model="numpy", inline="always")


@kernel
def unsigned(index):
    """`index` (known to be >= 0) as an unsigned integer, for indexing: Numba
    guards every signed index against wrapping around from the end, which in
    the event tree's loops cost 40 % of the instructions. Only for indexing:
    Numba mixes signed and unsigned integers into floats."""
    return np.uint64(index)


@intrinsic
def _pointer_to(typingctx, address, like):
    """The integer `address` as a pointer to elements of the array type of `like`."""
    pointer = types.CPointer(like.dtype)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], context.get_value_type(pointer))

    return pointer(address, like), codegen


@ir_inline_kernel
def unowned(array):
    """A view of `array` that Numba does not reference-count.

    Every array handed to an inlined kernel is reference-counted with an
    atomic instruction on the way in and out; in the event loop that cost
    a quarter of the run time. Views without an owner skip it. The caller
    keeps the array itself alive for as long as the view is used.
    """
    return carray(_pointer_to(array.ctypes.data, array), array.shape)


@intrinsic
def prefetch(typingctx, array, index):
    """Ask the memory system for the cache line of array[index], without waiting.

    At large N the event loop waits on memory: each event happens at a random
    place, so the records it reads are cold, and each read it has to wait for
    before it knows the next address costs a full miss. Prefetching what an
    event will need as soon as its address is known lets those misses overlap.
    """

    def codegen(context, builder, signature, args):
        data = context.make_array(signature.args[0])(context, builder, args[0]).data
        byte = ir.IntType(8).as_pointer()
        int32 = ir.IntType(32)
        fn = builder.module.declare_intrinsic(
            "llvm.prefetch", [byte], ir.FunctionType(ir.VoidType(), [byte, int32, int32, int32])
        )
        # Read access, keep in all cache levels, data cache.
        builder.call(fn, [builder.bitcast(builder.gep(data, [args[1]]), byte), int32(0), int32(3), int32(1)])
        return context.get_dummy_value()

    return types.void(array, types.intp), codegen
