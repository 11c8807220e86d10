"""The Numba kernels of the horizon core, one concept a module (method.html section 4).

Imported lazily through ``core.numba_runtime.kernels("_horizon_kernels")``, which
gathers the entry points; nothing outside ``core`` imports these modules.
"""
