"""libclouds: volumetric cloud plates, queries, noise bakes and plate checks from Python.

A thin binding of the C++ library (docs/PYTHON.md): scenes, texture sets, ``render`` (numpy
arrays over the plate's own buffers), ``Query`` (density, weather, transmittance, the sun's
transmittance and radiance over float32 (N, 3) arrays), the texture bakers and cloudcheck's
``compare``. Bad input raises ``libclouds.Error`` (a ValueError) with the library's message,
which names the file or scene key; a wrong array dtype raises TypeError.
"""
import os

from ._core import (CheckPlate, CheckThresholds, Error, Plate, Query, Scene, TextureSet, bake_alto,
                    bake_blue_noise, bake_curl, bake_detail, bake_shape, bake_weather, render,
                    weather_random)
from ._core import _compare

Error.__module__ = "libclouds"  # raised as libclouds.Error, as the package exports it

__all__ = ["CheckPlate", "CheckThresholds", "Error", "Plate", "Query", "Scene", "TextureSet", "bake_alto",
           "bake_blue_noise", "bake_curl", "bake_detail", "bake_shape", "bake_weather", "compare", "render",
           "weather_random"]


def _check_plate(plate):
    # what cloudcheck reads: an EXR file, a render of this module, or premultiplied RGBA
    if isinstance(plate, CheckPlate):
        return plate
    if isinstance(plate, (str, os.PathLike)):
        return CheckPlate.read(plate)
    if isinstance(plate, Plate):
        return CheckPlate(plate.rgba, plate.scene)
    return CheckPlate(plate)


def compare(reference, candidate, thresholds=None, flip=True):
    """cloudcheck's comparison of a candidate plate against a reference.

    Each is a CheckPlate, an EXR path, a Plate or a float32 (height, width, 4) array. Returns
    cloudcheck's JSON report as a dict (``verdict``, ``channels``, ``localisation``, ...) with
    ``error_map`` and ``flip_map`` (height, width) arrays added.
    """
    return _compare(_check_plate(reference), _check_plate(candidate), thresholds, flip)
