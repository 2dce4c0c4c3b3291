"""Scratch arrays on a compiled function's stack (small per-call buffers without a heap allocation), and a
whole-block vector update on them."""

from __future__ import annotations

from typing import Any

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def stack_pointer(typingctx: Any, size: Any) -> Any:
    """A pointer to `size` (a literal) float64 on the stack of the compiled function (its entry block)."""
    if not isinstance(size, types.IntegerLiteral):
        return None
    n = size.literal_value

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return cgutils.alloca_once(builder, context.get_value_type(types.float64), size=n)

    return types.CPointer(types.float64)(size), codegen


BLOCK = 16
"""doubles that `add_scaled_block` updates at once"""


@intrinsic
def add_scaled_block(typingctx: Any, acc: Any, x: Any, src: Any, offset: Any) -> Any:
    """acc[0:16] += x * src[offset:offset + 16] as one 16-wide vector operation (multiply and add, fused where
    the CPU has FMA), for `acc` from `stack_pointer(16)`, float64 `x` and a contiguous 1-d float64 `src`.

    Numba vectorises loops but not straight-line code (its SLP vectoriser is off), so a loop over j of these
    keeps 16 running sums in vector registers. Each sum is still taken in order over j: the same bits as the
    scalar loop with fused multiply-adds, at any vector width. No bounds check: offset + 16 <= src.size is the
    caller's.
    """
    if not (
        isinstance(acc, types.CPointer)
        and acc.dtype == types.float64
        and isinstance(x, types.Float)
        and isinstance(src, types.Array)
        and src.ndim == 1
        and src.layout == "C"
        and src.dtype == types.float64
        and isinstance(offset, types.Integer)
    ):
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        acc_p, xv, arr, off = args
        data = context.make_array(signature.args[2])(context, builder, arr).data
        vec = ir.VectorType(ir.DoubleType(), BLOCK)
        xv = context.cast(builder, xv, signature.args[1], types.float64)
        off = context.cast(builder, off, signature.args[3], types.intp)
        lane0 = builder.insert_element(ir.Constant(vec, ir.Undefined), xv, ir.Constant(ir.IntType(32), 0))
        zeros = ir.Constant(ir.VectorType(ir.IntType(32), BLOCK), [0] * BLOCK)
        splat = builder.shuffle_vector(lane0, ir.Constant(vec, ir.Undefined), zeros)  # x in every lane
        v = builder.load(builder.bitcast(builder.gep(data, [off]), vec.as_pointer()), align=8)
        a_p = builder.bitcast(acc_p, vec.as_pointer())
        product = builder.fmul(splat, v, flags=("contract",))
        total = builder.fadd(builder.load(a_p, align=8), product, flags=("contract",))
        builder.store(total, a_p, align=8)
        return context.get_dummy_value()

    return types.void(acc, x, src, offset), codegen


__all__ = ["BLOCK", "add_scaled_block", "stack_pointer"]
