"""Every Numba kernel of the engine, one concept a module (method.html sections 3 to 5).

Imported lazily through ``core.numba_runtime.kernels``: ``"kernels.horizon_entry"`` gathers
the sweep's entry points, ``"kernels.exact_march"`` is the exact per-cell ray march; nothing
outside ``core`` imports these modules.
"""
from ..numba_runtime import key_cache_dir

# every kernel module is cached in the keyed folder (numba_runtime.cache_folder), however it
# is first imported: a dispatcher takes Numba's cache folder when its module is imported
key_cache_dir()
