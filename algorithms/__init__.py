"""The SkyShade Processing algorithms."""


def all_algorithms():
    from .horizon import HorizonAlgorithm

    algs = [HorizonAlgorithm()]
    try:
        from .multihillshade import MultiHillshadeAlgorithm
        algs.append(MultiHillshadeAlgorithm())
    except ImportError:
        pass
    return algs
