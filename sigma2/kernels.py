"""The translator's kernel library: ``semantics.execute_counted`` and ``alu.py``'s address kernels,
compiled by numba to LLVM IR, for the translated code to call and LLVM to inline.

The block translator writes no arithmetic of its own: ``codegen.py`` calls these functions
with each word's fields as constants, and ``translate.py`` links the library into the module
(``link``) before optimising it, so that after inlining only what the word does is left, and
only the block structure and the constant folding are the translator's own. The library
(``ir_text``) holds, in the C calling convention:

- ``execute_name(h, counted)`` for each handler ``h`` of ``semantics.HANDLERS``: ``{i64 x 12}
  (i64 w, ea, ew, p, l, t, x1, x2, e, a, ov, c)``, which is ``semantics.execute_counted(h,
  ...)`` (``EXECUTE``); with ``counted`` false its events are 0 (``semantics.execute``: the
  code of a run without a profile, in which LLVM drops the events' computation);
- ``DIRECT_BASE``: ``i64 (i64 w, p, x2)``, ``alu.direct_base``; ``POST_INDEX``: ``i64 (i64
  address, w, x1)``, ``alu.post_index`` (``ADDRESS``).

numba compiles ``semantics.execute_counted`` once (the same source the profiled interpreter
compiles inline, its kernels registered by ``jit.py``); a small wrapper per handler passes the
handler as a constant, and LLVM optimises each wrapper down to that handler's case. That
takes a few seconds, once per process that translates new code: ``translate.py`` keeps the text
on disk with the object code, under a name stamped with everything it depends on.
"""
from __future__ import annotations

import functools

import llvmlite.binding as llvm
from llvmlite import ir
from numba import njit, types

from sigma2 import alu, jit, semantics

I64 = ir.IntType(64)
RESULTS = 12
"""``semantics.execute_counted``'s results: p l t x1 x2 e a ov c, store, positions, events."""
EXECUTE = ir.FunctionType(ir.LiteralStructType([I64] * RESULTS), [I64] * 12)
ADDRESS = ir.FunctionType(I64, [I64] * 3)
DIRECT_BASE, POST_INDEX = "sigma2_direct_base", "sigma2_post_index"
SOURCES = jit.KERNEL_MODULES
"""The modules whose contents decide the library (with numba's and llvmlite's versions)."""


def execute_name(handler: int, counted: bool) -> str:
    return f"sigma2_execute_{'counted_' if counted else ''}{handler}"


def library_functions() -> tuple[str, ...]:
    """The library's functions."""
    return tuple(execute_name(h, counted) for counted in (False, True)
                 for h in semantics.HANDLERS) + (DIRECT_BASE, POST_INDEX)


class Declared:
    """The library's functions declared in one module (``codegen``'s): ``execute[h]`` counts
    the events if ``counted`` (a profiled translation), else gives 0 for them."""

    def __init__(self, module: ir.Module, counted: bool):
        self.execute = {h: ir.Function(module, EXECUTE, execute_name(h, counted))
                        for h in semantics.HANDLERS}
        self.direct_base = ir.Function(module, ADDRESS, DIRECT_BASE)
        self.post_index = ir.Function(module, ADDRESS, POST_INDEX)


def _numba_function(module: ir.Module, function, signature) -> tuple[ir.Function, str, object]:
    """``function`` compiled by numba for ``signature``: its declaration in ``module``, its
    library's IR text and numba's target context (which knows its calling convention)."""
    compiled = njit(signature)(function).overloads[signature.args]
    context = compiled.target_context
    kind = context.call_conv.get_function_type(signature.return_type, signature.args)
    declared = ir.Function(module, kind, compiled.fndesc.mangled_name)
    return declared, compiled.library.get_llvm_str(), context


def _call(builder: ir.IRBuilder, numba_function, context, signature, args) -> ir.Value:
    """A call of a numba function (its status ignored: these kernels cannot fail)."""
    _, value = context.call_conv.call_function(builder, numba_function, signature.return_type,
                                               signature.args, args)
    return value


def _wrappers(module: ir.Module) -> list[str]:
    """Define the library's functions in ``module``, calling numba's; its libraries' IR."""
    i64 = types.int64
    execute_signature = types.UniTuple(i64, RESULTS)(*[i64] * 13)
    address_signature = i64(i64, i64, i64)
    execute, library, context = _numba_function(module, semantics.execute_counted,
                                                execute_signature)
    libraries = [library]
    for counted in (False, True):
        for h in semantics.HANDLERS:
            wrapper = ir.Function(module, EXECUTE, execute_name(h, counted))
            b = ir.IRBuilder(wrapper.append_basic_block())
            value = _call(b, execute, context, execute_signature,
                          [ir.Constant(I64, h)] + list(wrapper.args))
            result = ir.Constant(EXECUTE.return_type, None)
            for k in range(RESULTS if counted else RESULTS - 1):
                result = b.insert_value(result, b.extract_value(value, k), k)
            b.ret(result if counted else b.insert_value(result, ir.Constant(I64, 0),
                                                        RESULTS - 1))
    for name, kernel in ((DIRECT_BASE, alu.direct_base), (POST_INDEX, alu.post_index)):
        compiled, library, context = _numba_function(module, kernel, address_signature)
        libraries.append(library)
        wrapper = ir.Function(module, ADDRESS, name)
        b = ir.IRBuilder(wrapper.append_basic_block())
        b.ret(_call(b, compiled, context, address_signature, list(wrapper.args)))
    return libraries


def _internalise(module: llvm.ModuleRef, keep: frozenset[str] = frozenset()) -> None:
    """Every definition of ``module`` but ``keep`` internal (LLVM drops it once unused) and
    always inlined."""
    for function in module.functions:
        if not function.is_declaration and function.name not in keep:
            function.linkage = llvm.Linkage.internal
            function.add_function_attribute("alwaysinline")
    for variable in module.global_variables:
        if not variable.is_declaration:
            variable.linkage = llvm.Linkage.internal


def target_machine():
    """A target machine for the host CPU: a new one each time, since an execution engine
    takes ownership of its own (and disposes of it with itself)."""
    llvm.initialize_native_target()
    llvm.initialize_native_asmprinter()
    return llvm.Target.from_default_triple().create_target_machine(
        cpu=llvm.get_host_cpu_name(), features=llvm.get_host_cpu_features().flatten(),
        opt=3, codemodel="jitdefault")


def optimise(module: llvm.ModuleRef, tm) -> None:
    """LLVM's optimisation at level 2 for ``tm``'s CPU, in place."""
    module.triple, module.data_layout = tm.triple, str(tm.target_data)
    module.verify()
    builder = llvm.create_pass_builder(tm, llvm.create_pipeline_tuning_options(speed_level=2))
    builder.getModulePassManager().run(module, builder)


@functools.cache
def ir_text() -> str:
    """The library's optimised IR for the host CPU (compiled once per process)."""
    module = ir.Module(name="sigma2_kernels")
    libraries = _wrappers(module)
    linked = llvm.parse_assembly(str(module))
    for library in libraries:
        linked.link_in(llvm.parse_assembly(library))
    _internalise(linked, frozenset(library_functions()))
    optimise(linked, target_machine())
    return str(linked)


def link_library(module: llvm.ModuleRef, text: str) -> None:
    """Link the library (``text``: ``ir_text``) into ``module``, to be inlined."""
    module.link_in(llvm.parse_assembly(text))
    _internalise(module, frozenset(f.name for f in module.functions
                                   if not f.is_declaration and f.name not in library_functions()))
