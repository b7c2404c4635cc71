"""Options of the scenario scripts: the common command-line flags (or a yade-batch table row), validated, and the
particle size convention."""
import argparse
import math
import os
import sys

from yade import utils
from yade.minieigenHP import Vector3
from yade.wrapper import Ip2_FrictMat_FrictMat_SuperellipsoidPhys, Superellipsoid

from .bodies import polySuperellipsoidShape


def positiveFloat(text):
	"""argparse type: a finite float > 0."""
	value = float(text)
	if not (math.isfinite(value) and value > 0):
		raise argparse.ArgumentTypeError("must be a finite number > 0, got %r" % (text,))
	return value


def nonNegativeFloat(text):
	"""argparse type: a finite float >= 0."""
	value = float(text)
	if not (math.isfinite(value) and value >= 0):
		raise argparse.ArgumentTypeError("must be a finite number >= 0, got %r" % (text,))
	return value


def positiveInt(text):
	"""argparse type: an integer >= 1."""
	value = int(text)
	if value < 1:
		raise argparse.ArgumentTypeError("must be an integer >= 1, got %r" % (text,))
	return value


def nonNegativeInt(text):
	"""argparse type: an integer >= 0."""
	value = int(text)
	if value < 0:
		raise argparse.ArgumentTypeError("must be an integer >= 0, got %r" % (text,))
	return value


def dampingValue(text):
	"""argparse type: NewtonIntegrator's numerical damping, a float in [0, 1)."""
	value = float(text)
	if not (math.isfinite(value) and 0 <= value < 1):
		raise argparse.ArgumentTypeError("must be in [0, 1), got %r" % (text,))
	return value


def _restitution(text):
	"""argparse type: a coefficient of restitution, by the rule of the contact law's Ip2 (ValueError there)."""
	value = float(text)
	try:
		Ip2_FrictMat_FrictMat_SuperellipsoidPhys(restitution=value)
	except ValueError as error:
		raise argparse.ArgumentTypeError(str(error)) from None
	return value


def _poisson(text):
	value = float(text)
	if not (math.isfinite(value) and -1 < value < 0.5):
		raise argparse.ArgumentTypeError("must be in (-1, 0.5), got %r" % (text,))
	return value


def _shapeIndex(text):
	"""argparse type: a shape index s1 = s2, by the rule of the Superellipsoid shape (ValueError there)."""
	value = float(text)
	try:
		Superellipsoid(halfLengths=Vector3(1, 1, 1), shapeIndices=(value, value))
	except ValueError as error:
		raise argparse.ArgumentTypeError(str(error)) from None
	return value


POLY_SHAPES = {'egg': (1.0, 1.0, 1.0, 1.0, 1.6, 1.0), 'polyspheroid': (1.0, 1.0, 1.0, 1.0, 1.3, 1.3), 'tablet': (1.0, 1.0, 1.0, 1.0, 0.45, 0.2)}
"""Poly-super-ellipsoids of ``--shape``, relative half-lengths along +x, -x, +y, -y, +z, -z: an egg of two half-spheroids
(aspect 1.3, one end blunter), the spheroid of the egg's aspect as a poly-super-ellipsoid of equal sides (the egg's
symmetric control, placed as the egg is) and a tablet with one domed face (aspect 0.33)."""

COMMON_OPTIONS = [
        ('--model', dict(choices=('se', 'ms'), default='se', help="particle model: se (super-ellipsoid) or ms (multi-sphere clump); default %(default)s")),
        ('--spheres', dict(type=positiveInt, default=5, help="member spheres per ms clump; default %(default)s")),
        ('--aspect', dict(type=positiveFloat, default=1.5, help="aspect ratio long/short half-length, > 1 prolate, < 1 oblate; default %(default)s")),
        ('--diameter', dict(type=positiveFloat, default=0.01, help="volume-equivalent diameter [m]; default %(default)s")),
        ('--shape-index', dict(type=_shapeIndex, default=2.0, help="super-ellipsoid shape index s1 = s2 (se only; ms needs 2); default %(default)s")),
        (
                '--shape',
                dict(
                        choices=('superellipsoid',) + tuple(sorted(POLY_SHAPES)),
                        default='superellipsoid',
                        help="particle shape: superellipsoid (of --aspect), or a poly-super-ellipsoid of its own aspect (se only): " +
                        ', '.join('%s %s' % (name, ratios) for name, ratios in sorted(POLY_SHAPES.items())) +
                        " (half-lengths along +x, -x, +y, -y, +z, -z, scaled to --diameter); default %(default)s"
                )
        ),
        ('--particles', dict(type=positiveInt, default=200, help="number of particles; default %(default)s")),
        ('--seed', dict(type=nonNegativeInt, default=1, help="random seed of the generation; default %(default)s")),
        ('--density', dict(type=positiveFloat, default=2500.0, help="particle density [kg/m^3]; default %(default)s")),
        ('--young', dict(type=positiveFloat, default=1e7, help="Young's modulus [Pa]; default %(default)s")),
        ('--poisson', dict(type=_poisson, default=0.3, help="Poisson's ratio [-]; default %(default)s")),
        ('--friction', dict(type=nonNegativeFloat, default=0.5, help="sliding friction coefficient (tan of the friction angle) [-]; default %(default)s")),
        ('--restitution', dict(type=_restitution, default=0.5, help="coefficient of restitution in (0, 1]; default %(default)s")),
        (
                '--rolling-friction',
                dict(
                        type=nonNegativeFloat,
                        default=0.0,
                        help="rolling resistance coefficient mu_r [-] of engines(); blocky shapes take 0.2 to come to rest; default %(default)s"
                )
        ),
        (
                '--twisting',
                dict(
                        type=int,
                        choices=(0, 1),
                        default=1,
                        help="twisting resistance of engines() (1: on, 0: spin about the contact normal is free, as in YADE's Hertz-Mindlin); default %(default)s"
                )
        ),
        ('--out', dict(default='out', help="output folder (created); default %(default)s")),
        ('--vtk-every', dict(type=nonNegativeInt, default=0, help="write a VTK snapshot every this many steps, 0: never; default %(default)s")),
]
"""(flag, argparse keyword arguments) of the options common to all scenarios."""


def optionName(flag):
	"""The attribute and yade-batch table column name of a flag: '--shape-index' -> 'shapeIndex'."""
	head, *rest = flag.lstrip('-').split('-')
	return head + ''.join(word.capitalize() for word in rest)


def parseOptions(description, extra=(), defaults=None, argv=None):
	"""Parse and validate the scenario's options; exit with status 2 and a message on bad input.

	:param str description: the script's one-line description (``--help``).
	:param extra: scenario-specific options, a list of (flag, argparse keyword arguments); use the ``type`` helpers
	   of this module (:func:`positiveFloat`, ...) so that bad values are refused by the parser.
	:param dict defaults: replaced defaults of common or extra options, by attribute name (e.g. ``{'particles': 300}``).
	:param argv: the arguments (default ``sys.argv[1:]``, which is what ``yade -x script.py args`` passes).
	:return: an ``argparse.Namespace`` with the attributes named by :func:`optionName` (``model``, ``spheres``,
	   ``aspect``, ``diameter``, ``shapeIndex``, ``particles``, ``seed``, ``density``, ``young``, ``poisson``,
	   ``friction``, ``restitution``, ``rollingFriction``, ``twisting``, ``out``, ``vtkEvery`` and the extra ones), plus ``halfLengths`` (a, b, c) [m]
	   (:func:`halfLengthsFor`) and ``polyHalfLengths`` (:func:`polyHalfLengthsFor`: None, or the six of ``--shape``,
	   whose ``halfLengths`` are then its enclosing sphere's radius thrice: what placement and sizes take). ms needs shapeIndex 2, so ``shapeIndex`` is the particle surface's index for both.

	Under yade-batch (environment variable ``YADE_BATCH`` = table:line) the values come from the table row instead
	(without an ``out`` column each job writes into ``DEFAULT_OUT/TABLE-LINE``, TABLE the table's name without its
	extension),
	through ``yade.utils.readParamsFromTable`` (columns named like the attributes, strings quoted, e.g. ``'ms'``;
	``*`` keeps the default; unknown columns are refused); they are then checked by the same parser.
	"""
	options = list(COMMON_OPTIONS) + list(extra)
	parser = argparse.ArgumentParser(prog=os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else None, description=description)
	for flag, settings in options:
		parser.add_argument(flag, dest=optionName(flag), **settings)
	if defaults:
		parser.set_defaults(**defaults)
	if os.environ.get('YADE_BATCH'):
		argv = _tableArguments(parser, options)
	values = parser.parse_args(sys.argv[1:] if argv is None else argv)
	_checkCombination(parser, values)
	values.polyHalfLengths = polyHalfLengthsFor(values.shape, values.diameter, values.shapeIndex)
	if values.polyHalfLengths:
		radius = polySuperellipsoidShape(values.polyHalfLengths, (values.shapeIndex, values.shapeIndex)).boundingRadius()
		values.halfLengths = (radius, radius, radius)
	else:
		values.halfLengths = halfLengthsFor(values.aspect, values.diameter, values.shapeIndex)
	return values


def _tableArguments(parser, options):
	"""Command-line arguments equivalent to the yade-batch table row (readParamsFromTable), for the same parser.

	readParamsFromTable gets the string 'None' as every default: it returns that string for columns absent from the
	table and evaluates it to None for ``*`` cells (YADE 2023.02a evaluates the default itself there, which fails for
	non-string defaults); both leave the parser's default.
	"""
	import yade.params
	names = {optionName(flag): flag for flag, _ in options}
	try:
		utils.readParamsFromTable(noTableOk=True, **{name: 'None' for name in names})
	except (NameError, RuntimeError, OSError, SyntaxError, ValueError) as error:
		parser.error("yade-batch table %s: %s" % (os.environ.get('YADE_BATCH'), error))
	arguments = []
	for name, flag in names.items():
		value = getattr(yade.params.table, name)
		if value is True:
			arguments.append(flag)
		elif value not in (None, 'None', False):
			arguments += [flag, str(value)]
	if '--out' not in arguments:  # one folder per job: the jobs of a table run side by side
		table, _, line = os.environ['YADE_BATCH'].rpartition(':')
		job = '%s-%s' % (os.path.splitext(os.path.basename(table))[0], line)
		arguments += ['--out', os.path.join(parser.get_default('out'), job)]
	return arguments


def _checkCombination(parser, values):
	"""Refuse option combinations (parser.error: message, exit status 2) and an unwritable output folder."""
	if values.model == 'ms' and values.shape != 'superellipsoid':
		parser.error("--model ms approximates ellipsoids: --shape %s is a poly-super-ellipsoid (se only)" % values.shape)
	if values.model == 'ms' and values.shapeIndex != 2:
		parser.error("--model ms approximates ellipsoids: --shape-index must be 2, got %g" % values.shapeIndex)
	if values.model == 'ms' and values.aspect == 1 and values.spheres != 1:
		parser.error("--model ms with --aspect 1 is a sphere, represented exactly by --spheres 1 (got %d)" % values.spheres)
	try:
		os.makedirs(values.out, exist_ok=True)
		probe = os.path.join(values.out, '.writable')
		with open(probe, 'w'):
			pass
		os.remove(probe)
	except OSError as error:
		parser.error("--out %s is not a writable folder: %s" % (values.out, error))


def polyHalfLengthsFor(shape, diameter, shapeIndex=2.0):
	"""The six half-lengths [m] (+x, -x, +y, -y, +z, -z) of the poly-super-ellipsoid ``shape`` of POLY_SHAPES with the
	volume of a sphere of `diameter` [m], for shape indices s1 = s2 = shapeIndex; None for 'superellipsoid'."""
	if shape == 'superellipsoid':
		return None
	ratios = POLY_SHAPES[shape]
	unit = polySuperellipsoidShape(ratios, (shapeIndex, shapeIndex))
	scale = (math.pi * diameter**3 / 6.0 / unit.volume())**(1.0 / 3.0)
	return tuple(scale * x for x in ratios)


def halfLengthsFor(aspect, diameter, shapeIndex=2.0):
	"""Half-lengths (a, b, c) [m] of the particle of aspect ratio `aspect` with the volume of a sphere of `diameter` [m].

	Prolate (aspect >= 1): (aspect c, c, c); oblate (aspect < 1): (a, a, aspect a). The volume is the exact
	super-ellipsoid volume for shape indices s1 = s2 = shapeIndex (2: the ellipsoid, 4/3 pi abc).
	"""
	unit = (aspect, 1.0, 1.0) if aspect >= 1 else (1.0, 1.0, aspect)
	unitVolume = Superellipsoid(halfLengths=Vector3(*unit), shapeIndices=(shapeIndex, shapeIndex)).volume()
	scale = (math.pi * diameter**3 / 6.0 / unitVolume)**(1.0 / 3.0)
	return tuple(scale * x for x in unit)
