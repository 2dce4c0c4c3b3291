"""Scratch arrays on a compiled function's stack (small per-call buffers without a heap allocation), and
whole-block vector operations on them: a multiply-add and an exponential."""

from __future__ import annotations

import math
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


EXP_LANES = 8
"""doubles that `exp_block` exponentiates at once"""
EXP_MIN, EXP_MAX = -708.0, 709.0
"""`exp_block` clamps its arguments to this range: the results stay normal, finite numbers"""
_LOG2E = 1.4426950408889634
_LN2_HI = 0.6931471805599453
"""ln 2 rounded to double; with `_LN2_LO` (ln 2 - `_LN2_HI`) it reduces the argument exactly enough for 1 ulp"""
_LN2_LO = 2.3190468138462996e-17
_TAYLOR = tuple(1.0 / math.factorial(n) for n in range(14))


@intrinsic
def exp_block(typingctx: Any, buf: Any) -> Any:
    """buf[0:8] = exp(buf[0:8]) in place, as one 8-wide vector computation, for `buf` from `stack_pointer(8)`.

    libm's exp is a call per value, which numba never vectorises. Here: x clamped to [EXP_MIN, EXP_MAX],
    x = k ln 2 + r with k = floor(x log2(e) + 1/2) (so |r| <= ln(2)/2 + rounding), exp(r) as its Taylor
    polynomial to degree 13 (truncation < 2e-17 relative), evaluated as 1 + (r + r^2 q(r)) with q by Estrin's
    scheme (a short dependency chain), scaled by 2^k built in the exponent bits. Every multiply-add is an
    explicit fused one (llvm.fma): the same bits on every x86-64 CPU with FMA, at any vector width. Within 1
    ulp of the correctly rounded exp over the whole range (tests/physics/test_scratch.py); the argument must
    not be NaN.
    """
    if not (isinstance(buf, types.CPointer) and buf.dtype == types.float64):
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        vec = ir.VectorType(ir.DoubleType(), EXP_LANES)
        ivec = ir.VectorType(ir.IntType(64), EXP_LANES)
        fma_fn = builder.module.declare_intrinsic(
            f"llvm.fma.v{EXP_LANES}f64", (), ir.FunctionType(vec, [vec, vec, vec])
        )
        floor_fn = builder.module.declare_intrinsic(f"llvm.floor.v{EXP_LANES}f64", (), ir.FunctionType(vec, [vec]))

        def const(v: float) -> Any:
            return ir.Constant(vec, [v] * EXP_LANES)

        def fma(a: Any, b: Any, c: Any) -> Any:
            return builder.call(fma_fn, [a, b, c])

        ptr = builder.bitcast(args[0], vec.as_pointer())
        x = builder.load(ptr, align=8)
        x = builder.select(builder.fcmp_ordered("<", x, const(EXP_MIN)), const(EXP_MIN), x)
        x = builder.select(builder.fcmp_ordered(">", x, const(EXP_MAX)), const(EXP_MAX), x)
        k = builder.call(floor_fn, [builder.fadd(builder.fmul(x, const(_LOG2E)), const(0.5))])
        r = fma(builder.fneg(k), const(_LN2_HI), x)
        r = fma(builder.fneg(k), const(_LN2_LO), r)
        # q(r) = sum_{n=2}^{13} r^(n-2) / n!, by Estrin: pairs, then pairs of pairs in r^2, r^4, r^8
        c = _TAYLOR
        q1 = [fma(const(c[2 * i + 3]), r, const(c[2 * i + 2])) for i in range(6)]
        r2 = builder.fmul(r, r)
        q2 = [fma(q1[2 * i + 1], r2, q1[2 * i]) for i in range(3)]
        r4 = builder.fmul(r2, r2)
        q = fma(q2[2], builder.fmul(r4, r4), fma(q2[1], r4, q2[0]))
        e = builder.fadd(fma(q, r2, r), const(1.0))
        # 2^k: k + 1023 in the exponent field (1 <= k + 1023 <= 2046 in the clamped range)
        bits = builder.shl(
            builder.add(builder.fptosi(k, ivec), ir.Constant(ivec, [1023] * EXP_LANES)),
            ir.Constant(ivec, [52] * EXP_LANES),
        )
        builder.store(builder.fmul(e, builder.bitcast(bits, vec)), ptr, align=8)
        return context.get_dummy_value()

    return types.void(buf), codegen


__all__ = ["BLOCK", "EXP_LANES", "EXP_MAX", "EXP_MIN", "add_scaled_block", "exp_block", "stack_pointer"]
