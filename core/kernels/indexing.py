"""How the sweep's per-column loops address memory (method.html section 4.7).

* :func:`at`: Numba tests every signed index for a negative value (counting
  from the end) before it reads or writes; an index cast to an unsigned integer
  skips the test.  Only for indices that cannot be negative.
* :func:`prefetch`: a line's cells step across the rows of the heights, a
  pattern that the processor's own prefetchers do not follow; the gathering pass
  asks for the row it reaches next some columns ahead.
"""
import numpy as np
from llvmlite import ir as llvm_ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic


@njit(cache=True, nogil=True, inline="always")
def at(i):
    """``i`` (>= 0) as an unsigned index."""
    return np.uintp(i)


@intrinsic
def prefetch(typingctx, array, i, j):
    """Ask the processor to fetch ``array[i, j]`` of a 2-D array into its caches.  Nothing
    is read and nothing can fault: an element outside the array is harmless."""
    if not (isinstance(array, types.Array) and array.ndim == 2 and
            isinstance(i, types.Integer) and isinstance(j, types.Integer)):
        return None

    def codegen(context, builder, signature, args):
        array_type, i_type, j_type = signature.args
        ary = context.make_array(array_type)(context, builder, args[0])
        indices = [context.cast(builder, args[1], i_type, types.intp),
                   context.cast(builder, args[2], j_type, types.intp)]
        pointer = cgutils.get_item_pointer2(context, builder, data=ary.data,
                                            shape=cgutils.unpack_tuple(builder, ary.shape),
                                            strides=cgutils.unpack_tuple(builder, ary.strides),
                                            layout=array_type.layout, inds=indices)
        i32 = llvm_ir.IntType(32)
        hint = llvm_ir.FunctionType(llvm_ir.VoidType(), [cgutils.voidptr_t, i32, i32, i32])
        fetch = builder.module.declare_intrinsic("llvm.prefetch", [cgutils.voidptr_t], hint)
        # a read, kept in every cache level, of data
        builder.call(fetch, [builder.bitcast(pointer, cgutils.voidptr_t), i32(0), i32(3), i32(1)])
        return context.get_dummy_value()
    return types.void(array, i, j), codegen
