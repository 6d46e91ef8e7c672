"""The kinsweep wheel: the package assembled by the CMake build, compiled module included.

Nothing is compiled here; the extension was built by CMake. Claiming extension modules
makes the wheel a platform wheel (cpXY-cpXY-<platform>, installed to platlib) rather
than a pure one that pip would install for any interpreter.
"""

from setuptools import setup
from setuptools.dist import Distribution


class PrebuiltExtensionDistribution(Distribution):
    def has_ext_modules(self):
        return True


setup(
    distclass=PrebuiltExtensionDistribution,
    packages=["kinsweep"],
    package_data={"kinsweep": ["_kinsweep*.so", "*.pyi", "py.typed"]},
    include_package_data=False,
    zip_safe=False,
)
