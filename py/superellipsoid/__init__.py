"""Super-ellipsoid and multi-sphere particles for YADE (You & Zhao 2018, Powder Technology).

Inside yade::

	from superellipsoid import superellipsoid, engines, criticalTimeStep
	O.engines = engines(gravity=(0, 0, -9.81), restitution=0.5)
	O.bodies.append(superellipsoid((0, 0, 0.05), (0.02, 0.01, 0.01), shapeIndices=(2, 2)))
	O.dt = criticalTimeStep()

The same ellipsoid as a clump of 9 spheres with the exact ellipsoid mass and inertia: ``multisphere((0.1, 0, 0.05),
(0.02, 0.01, 0.01), 9)``. Scenario helpers (options, results, VTK) are in ``superellipsoid.scenario``.

The package is callable as its builder, and is what ``from superellipsoid import *`` (or ``import superellipsoid``)
binds to the name ``superellipsoid``: ``superellipsoid(center, halfLengths, ...)`` builds a body and
``superellipsoid.pack``, ``superellipsoid.export``, ... are the sub-modules, whichever import came first (the builder's
arguments: ``help(superellipsoid.bodies.superellipsoid)``).

The package also imports in plain Python 3 with numpy (no YADE): the multi-sphere geometry (``multisphereMembers``,
``multisphereShapeError``) works there; the names that need YADE then raise ImportError when used.
"""
import importlib
import importlib.util
import sys
import types

from .multisphere import multisphere, multisphereMembers
from .shapeerror import multisphereShapeError

_NEED_YADE = (
        'superellipsoid', 'superellipsoidShape', 'polySuperellipsoid', 'polySuperellipsoidShape', 'setAngularVelocity', 'engines', 'criticalTimeStep',
        'hertzContactTime', 'linearContactTime', 'prepareForMpy'
)
"""Public names defined by the modules that import YADE (bodies, engines, mpisupport)."""

__all__ = list(_NEED_YADE) + ['multisphere', 'multisphereMembers', 'multisphereShapeError']

_WITHOUT_YADE = None
try:
	from .bodies import polySuperellipsoid, polySuperellipsoidShape, setAngularVelocity, superellipsoid, superellipsoidShape
	from .engines import criticalTimeStep, engines, hertzContactTime, linearContactTime
	from .mpisupport import prepareForMpy
except ModuleNotFoundError as error:
	if error.name != 'yade':
		raise
	_WITHOUT_YADE = error


def __getattr__(name):
	"""A sub-module, imported when first asked for (``superellipsoid.pack.cloud`` after ``import superellipsoid``);
	outside YADE, the YADE-dependent names raise a clear ImportError instead of a missing attribute."""
	if _WITHOUT_YADE is not None and name in _NEED_YADE:
		raise ImportError("superellipsoid.%s needs YADE (run the script with yade): %s" % (name, _WITHOUT_YADE))
	if importlib.util.find_spec('.' + name, __name__) is not None:
		return importlib.import_module('.' + name, __name__)
	raise AttributeError("module %r has no attribute %r" % (__name__, name))


class _CallablePackage(types.ModuleType):
	"""The package, which calls its builder (bodies.superellipsoid) when called."""

	def __call__(self, *args, **kwargs):
		try:
			from .bodies import superellipsoid as build
		except ModuleNotFoundError as missing:
			raise ImportError("superellipsoid() needs YADE (run the script with yade): %s" % (missing,)) from missing
		return build(*args, **kwargs)


sys.modules[__name__].__class__ = _CallablePackage
superellipsoid = sys.modules[__name__]  # the name a star import binds: the callable package, so sub-modules stay reachable
