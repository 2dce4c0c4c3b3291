"""Scratch arrays on a compiled function's stack: small per-call buffers without a heap allocation."""

from __future__ import annotations

from typing import Any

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


__all__ = ["stack_pointer"]
