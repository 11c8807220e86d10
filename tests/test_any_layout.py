"""core.numba_runtime.AnyLayout: one compiled entry per layout-free signature, found again
without typing the arguments (a fake dispatcher records what it is asked to compile)."""
from collections import namedtuple

import numpy as np

import _pkg  # noqa: F401
from skyshade.core.numba_runtime import AnyLayout

Record = namedtuple("Record", ["a", "b", "x"])
Other = namedtuple("Other", ["a", "b", "x"])


class FakeDispatcher:
    """Compiles by recording the signature; its entry returns that signature."""

    def __init__(self):
        self.compiled = []

    def compile(self, sig):
        self.compiled.append(sig)
        return lambda *args: sig


def test_views_of_one_array_share_an_entry():
    fake = FakeDispatcher()
    f = AnyLayout(fake, literal=(2,))
    z = np.zeros((4, 5))
    record = Record(z, np.zeros(5), 1.0)
    first = f(record, z, 0)
    for view in (z.T, z[::-1], z[:, ::-1], z[1:3, 1:4], np.asfortranarray(z)):
        assert f(Record(view, np.zeros(5), 2.5), view, 0) == first
    assert len(fake.compiled) == 1
    assert str(first[1]) == "array(float64, 2d, A)"


def test_what_changes_the_type_changes_the_entry():
    fake = FakeDispatcher()
    f = AnyLayout(fake, literal=(2,))
    z = np.zeros((4, 5))
    ro = z.copy()
    ro.flags.writeable = False
    base = f(Record(z, np.zeros(5), 1.0), z, 0)
    variants = [
        (Record(z, np.zeros(10)[::2], 1.0), z, 0),          # a strided 1-D array
        (Record(z, np.zeros(5, np.float32), 1.0), z, 0),    # another dtype
        (Record(z, np.zeros(5), 1), z, 0),                  # an int for a float
        (Record(z, np.zeros(5), np.float32(1.0)), z, 0),    # a NumPy scalar
        (Other(z, np.zeros(5), 1.0), z, 0),                 # another record class
        (Record(z, np.zeros(5), 1.0), ro, 0),               # a read-only array
        (Record(z, np.zeros(5), 1.0), np.zeros((2, 2, 2)), 0),  # more dimensions
        (Record(z, np.zeros(5), 1.0), z, 1),                # another literal
    ]
    sigs = [f(*args) for args in variants]
    assert len(fake.compiled) == 1 + len(variants)
    assert len({base, *sigs}) == 1 + len(variants)
    # and each is found again without compiling
    assert [f(*args) for args in variants] == sigs
    assert len(fake.compiled) == 1 + len(variants)
