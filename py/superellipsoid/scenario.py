"""Shared machinery of the scenario scripts (scripts/packing.py, drum.py, hopper.py) of You & Zhao (2018).

Every scene is written once and runs with either particle model:

* ``se``: one :yref:`Superellipsoid` per particle (shape indices s1 = s2 = ``shapeIndex``);
* ``ms``: a multi-sphere clump of ``spheres`` members approximating the ellipsoid (:mod:`superellipsoid.multisphere`).

Functions and classes:

* :func:`parseOptions` -- the common command-line options (or the row of a yade-batch table), validated;
* :func:`halfLengthsFor`, :func:`particleVolume`, :func:`createMaterial`, :func:`addParticle` -- particles;
* :func:`particleFrame`, :func:`particleAxis`, :func:`insideParticle`, :func:`supportValues`, :func:`supportExtent`,
  :func:`randomOrientation`, :func:`randomPlacement`, :func:`seedGenerators` -- geometry and randomness of a
  particle in the scene, the same for both models;
* :func:`kineticEnergy`, :func:`unbalancedForce`, :func:`coordinationNumber`, :func:`orderParameters` -- measures;
* :class:`ResultWriter` -- result.json, CSV time series, PNG plots, VTK snapshots and progress lines.

Particle shape conventions (``--aspect`` AR = long / short half-length): prolate (AR > 1) has one long local x axis,
(a, b, c) = (AR c, c, c); oblate (AR < 1) has two long axes x, y and a short z axis, (a, a, AR a); AR = 1 is a
sphere. The size is the diameter of the sphere of the same volume (the exact super-ellipsoid volume for se with
shapeIndex > 2; the ellipsoid's volume for ms, whose clump carries the ellipsoid's mass and inertia). The particle's
*axis* is its symmetry axis: the long axis of a prolate, the short axis (disc normal) of an oblate particle.
"""
import argparse
import json
import math
import os
import random
import sys
import time

import numpy as np

from yade import O, utils
from yade.minieigenHP import Quaternion, Vector3
from yade.wrapper import FrictMat, Superellipsoid

from .bodies import superellipsoid
from .multisphere import multisphere, multisphereShapeError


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


def _restitution(text):
	value = float(text)
	if not (math.isfinite(value) and 0 < value <= 1):
		raise argparse.ArgumentTypeError("must be in (0, 1], got %r" % (text,))
	return value


def _poisson(text):
	value = float(text)
	if not (math.isfinite(value) and -1 < value < 0.5):
		raise argparse.ArgumentTypeError("must be in (-1, 0.5), got %r" % (text,))
	return value


def _shapeIndex(text):
	value = float(text)
	if not (math.isfinite(value) and 2 <= value <= 10):
		raise argparse.ArgumentTypeError("must be in [2, 10] (2: ellipsoid, 10: near box), got %r" % (text,))
	return value


COMMON_OPTIONS = [
        ('--model', dict(choices=('se', 'ms'), default='se', help="particle model: se (super-ellipsoid) or ms (multi-sphere clump); default %(default)s")),
        ('--spheres', dict(type=positiveInt, default=5, help="member spheres per ms clump; default %(default)s")),
        ('--aspect', dict(type=positiveFloat, default=1.5, help="aspect ratio long/short half-length, > 1 prolate, < 1 oblate; default %(default)s")),
        ('--diameter', dict(type=positiveFloat, default=0.01, help="volume-equivalent diameter [m]; default %(default)s")),
        ('--shape-index', dict(type=_shapeIndex, default=2.0, help="super-ellipsoid shape index s1 = s2 (se only; ms needs 2); default %(default)s")),
        ('--particles', dict(type=positiveInt, default=200, help="number of particles; default %(default)s")),
        ('--seed', dict(type=nonNegativeInt, default=1, help="random seed of the generation; default %(default)s")),
        ('--density', dict(type=positiveFloat, default=2500.0, help="particle density [kg/m^3]; default %(default)s")),
        ('--young', dict(type=positiveFloat, default=1e7, help="Young's modulus [Pa]; default %(default)s")),
        ('--poisson', dict(type=_poisson, default=0.3, help="Poisson's ratio [-]; default %(default)s")),
        ('--friction', dict(type=nonNegativeFloat, default=0.5, help="sliding friction coefficient (tan of the friction angle) [-]; default %(default)s")),
        ('--restitution', dict(type=_restitution, default=0.5, help="coefficient of restitution in (0, 1]; default %(default)s")),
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
	   ``friction``, ``restitution``, ``out``, ``vtkEvery`` and the extra ones), plus ``halfLengths`` (a, b, c) [m]
	   (:func:`halfLengthsFor`). ms needs shapeIndex 2, so ``shapeIndex`` is the particle surface's index for both.

	Under yade-batch (environment variable ``YADE_BATCH`` = table:line) the values come from the table row instead,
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
	return arguments


def _checkCombination(parser, values):
	"""Refuse option combinations (parser.error: message, exit status 2) and an unwritable output folder."""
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


def halfLengthsFor(aspect, diameter, shapeIndex=2.0):
	"""Half-lengths (a, b, c) [m] of the particle of aspect ratio `aspect` with the volume of a sphere of `diameter` [m].

	Prolate (aspect >= 1): (aspect c, c, c); oblate (aspect < 1): (a, a, aspect a). The volume is the exact
	super-ellipsoid volume for shape indices s1 = s2 = shapeIndex (2: the ellipsoid, 4/3 pi abc).
	"""
	unit = (aspect, 1.0, 1.0) if aspect >= 1 else (1.0, 1.0, aspect)
	unitVolume = Superellipsoid(halfLengths=Vector3(*unit), shapeIndices=(shapeIndex, shapeIndex)).volume()
	scale = (math.pi * diameter**3 / 6.0 / unitVolume)**(1.0 / 3.0)
	return tuple(scale * x for x in unit)


def particleVolume(options, solid=False):
	"""Volume [m^3] of one particle of the options' model.

	:param options: the result of :func:`parseOptions` (``model``, ``halfLengths``, ``shapeIndex``, ``spheres``).
	:param bool solid: for ms, the volume of the union of the member spheres (quadrature, relative precision about
	   1e-5) instead of the nominal ellipsoid volume; se is the same either way.
	:return: the exact super-ellipsoid volume (se), the ellipsoid's volume (ms, nominal) or the clump's (ms, solid).
	"""
	if options.model == 'se':
		return Superellipsoid(halfLengths=Vector3(*options.halfLengths), shapeIndices=(options.shapeIndex, options.shapeIndex)).volume()
	nominal = 4.0 / 3.0 * math.pi * np.prod(options.halfLengths)
	if not solid:
		return nominal
	error = multisphereShapeError(options.halfLengths, options.spheres, volumeGrid=400, surfaceGrid=(4, 8))['volumeError']
	return nominal * (1.0 + error)


def createMaterial(options):
	"""Append the particles' FrictMat (density, young, poisson, friction angle atan(friction)) to O.materials; its id."""
	return O.materials.append(
	        FrictMat(density=options.density, young=options.young, poisson=options.poisson, frictionAngle=math.atan(options.friction), label='particles'))


def addParticle(model, center, orientation, options, material):
	"""Append one particle to the scene; return its id (the super-ellipsoid body's or the clump's).

	:param str model: 'se' or 'ms'.
	:param center: centre [m]; :param orientation: Quaternion or (w, x, y, z), local to global.
	:param options: the result of :func:`parseOptions` (halfLengths, shapeIndex, spheres).
	:param material: material id, label or instance (see ``yade.utils.sphere``).
	"""
	if model == 'se':
		return O.bodies.append(superellipsoid(center, options.halfLengths, (options.shapeIndex, options.shapeIndex), orientation, material))
	if model == 'ms':
		return multisphere(center, options.halfLengths, options.spheres, orientation, material)
	raise ValueError("model must be 'se' or 'ms', got %r" % (model,))


def randomOrientation(rng):
	"""A uniformly distributed random unit Quaternion (Shoemake 1992) from a numpy Generator."""
	u1, u2, u3 = rng.random(3)
	x = math.sqrt(1 - u1) * math.sin(2 * math.pi * u2)
	y = math.sqrt(1 - u1) * math.cos(2 * math.pi * u2)
	z = math.sqrt(u1) * math.sin(2 * math.pi * u3)
	w = math.sqrt(u1) * math.cos(2 * math.pi * u3)
	return Quaternion(w, x, y, z)


def randomPlacement(count, half, shapeIndices, lower, upper, rng, gap=0.0, attempts=2000):
	"""Random non-overlapping centres and orientations of `count` identical particles inside a box region.

	Random sequential addition: a candidate gets a uniformly random orientation, then a random centre at which its
	support extents along x, y, z (plus `gap`) stay inside [lower, upper]; it is accepted when, for every placed
	particle, the centre distance exceeds the sum of both support extents along the centre line plus `gap` (that
	plane separates them: a sufficient non-overlap test, tight for side-by-side and end-to-end neighbours).

	:param int count: number of particles; :param half: half-lengths (a, b, c) [m]; :param shapeIndices: (s1, s2).
	:param lower, upper: corners of the region [m]; :param rng: numpy Generator; :param float gap: clearance [m].
	:param int attempts: candidates tried per particle before giving up.
	:return: (centres (count, 3) [m], list of Quaternions).
	:raise RuntimeError: when a particle finds no place (the region is too small for `count`).
	"""
	half = np.asarray(half, dtype=float)
	lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
	centres, rotations, orientations = np.zeros((count, 3)), np.zeros((count, 3, 3)), []
	for n in range(count):
		for _ in range(attempts):
			orientation = randomOrientation(rng)
			rotation = np.array(orientation.toRotationMatrix())
			reach = supportValues(np.repeat(rotation[None], 3, axis=0), half, shapeIndices, np.eye(3)) + gap
			if np.any(upper - lower <= 2 * reach):
				continue
			centre = lower + reach + rng.random(3) * (upper - lower - 2 * reach)
			offsets = centre - centres[:n]
			distance = np.linalg.norm(offsets, axis=1)
			directions = offsets / distance[:, None] if n else offsets
			clearance = supportValues(rotations[:n], half, shapeIndices, directions) + supportValues(np.repeat(rotation[None], n, axis=0), half, shapeIndices, directions)
			if np.all(distance > clearance + gap):
				centres[n], rotations[n] = centre, rotation
				orientations.append(orientation)
				break
		else:
			raise RuntimeError("randomPlacement: no room for particle %d of %d in the region %s - %s after %d attempts" % (n + 1, count, lower, upper, attempts))
	return centres, orientations


def seedGenerators(seed):
	"""Seed Python's `random` (the builders' colours) and return a numpy Generator for the scene's randomness."""
	random.seed(seed)
	return np.random.default_rng(seed)


def particleFrame(body):
	"""(R, h, (s1, s2)) of a particle body: the 3x3 local-to-global rotation, the half-lengths [m] along its local axes
	and its shape indices (F = (|x/a|^s2 + |y/b|^s2)^(s1/s2) + |z/c|^s1 - 1, as :yref:`Superellipsoid`).

	For a super-ellipsoid they are its shape's; for an ms clump they are the ellipsoid it represents, recovered from
	the clump's exact ellipsoid mass and principal inertia: h_k^2 = 5 (I_i + I_j - I_k) / (2 m).
	"""
	rotation = np.array(body.state.ori.toRotationMatrix())
	if isinstance(body.shape, Superellipsoid):
		return rotation, np.array(body.shape.halfLengths), tuple(float(x) for x in body.shape.shapeIndices)
	inertia = np.array(body.state.inertia)
	return rotation, np.sqrt(5.0 * (inertia.sum() - 2.0 * inertia) / (2.0 * body.state.mass)), (2.0, 2.0)


def particleAxis(body):
	"""Unit vector (global) of the particle's symmetry axis: the local axis of the most distinct half-length
	(the long one of a prolate, the short one of an oblate particle); an arbitrary local axis for a sphere."""
	rotation, half, _ = particleFrame(body)
	distinct = [abs(2 * half[k] - half[(k + 1) % 3] - half[(k + 2) % 3]) for k in range(3)]
	return rotation[:, int(np.argmax(distinct))]


def supportValues(rotations, half, shapeIndices, directions):
	"""Extents [m] of particles from their centres along unit global directions (support function).

	:param rotations: (M, 3, 3) local-to-global rotation matrices; :param half: half-lengths (3,) or (M, 3) [m];
	:param shapeIndices: (s1, s2) of :yref:`Superellipsoid`; :param directions: (M, 3) unit vectors.
	:return: (M,) array, the exact support value: the surface is the unit sphere of the nested norm
	   ||(||(x/a, y/b)||_s2, z/c)||_s1, whose dual gives ||(||(a n_x, b n_y)||_q2, c n_z)||_q1 with n in the local frame
	   and 1/s + 1/q = 1. An ms clump lies inside its ellipsoid (2, 2), so it extends no farther.
	"""
	local = np.abs(np.einsum('mji,mj->mi', np.asarray(rotations, dtype=float), np.asarray(directions, dtype=float))) * half
	q1, q2 = (s / (s - 1.0) for s in shapeIndices)
	if q1 == q2:  # the same norm unnested: the placements (and so the published runs) of s1 = s2 stay bit for bit
		return (local**q1).sum(axis=1)**(1.0 / q1)
	inPlane = (local[:, 0]**q2 + local[:, 1]**q2)**(1.0 / q2)
	return (inPlane**q1 + local[:, 2]**q1)**(1.0 / q1)


def supportExtent(body, direction):
	"""Extent [m] of the particle body from its centre along a unit global direction (see :func:`supportValues`)."""
	rotation, half, indices = particleFrame(body)
	return float(supportValues(rotation[None], half, indices, np.asarray(direction, dtype=float)[None])[0])


def insideParticle(body, points, solid=False):
	"""Boolean mask of the (M, 3) global points [m] inside the particle.

	:param bool solid: for an ms clump, test the member spheres instead of the ellipsoid it represents.
	"""
	points = np.asarray(points, dtype=float)
	if solid and body.isClump:
		inside = np.zeros(len(points), dtype=bool)
		for memberId in body.shape.members:
			member = O.bodies[memberId]
			inside |= ((points - np.array(member.state.pos))**2).sum(axis=1) < member.shape.radius**2
		return inside
	rotation, half, (s1, s2) = particleFrame(body)
	u = np.abs((points - np.array(body.state.pos)) @ rotation / half)
	return (u[:, 0]**s2 + u[:, 1]**s2)**(s1 / s2) + u[:, 2]**s1 < 1.0


def kineticEnergy(ids):
	"""Total kinetic energy [J] of the particles `ids` (bodies or clumps): translational plus rotational about the
	principal axes, 1/2 m v^2 + 1/2 sum I_k w_k^2 with w in the body frame."""
	total = 0.0
	for i in ids:
		state = O.bodies[i].state
		localSpin = np.array(state.ori.conjugate() * state.angVel)
		total += 0.5 * state.mass * state.vel.squaredNorm() + 0.5 * float(np.dot(np.array(state.inertia), localSpin**2))
	return total


def unbalancedForce():
	"""YADE's unbalanced force ratio [-] (mean resultant force on dynamic bodies / mean contact force), NaN without
	contacts (yade.utils.unbalancedForce)."""
	return utils.unbalancedForce()


def contactPairs(ids):
	"""Set of particle pairs (i, j), i < j, of `ids` touching with a non-zero normal force; contacts between members of
	two clumps count once per clump pair, contacts with other bodies (walls) are left out."""
	owner = {}
	for i in ids:
		body = O.bodies[i]
		owner[i] = i
		if body.isClump:
			owner.update((memberId, i) for memberId in body.shape.members)
	pairs = set()
	for contact in O.interactions:
		if not contact.isReal or contact.phys.normalForce.squaredNorm() == 0:
			continue
		first, second = owner.get(contact.id1), owner.get(contact.id2)
		if first is not None and second is not None and first != second:
			pairs.add((min(first, second), max(first, second)))
	return pairs


def coordinationNumber(ids):
	"""Mean number of particle-particle contacts per particle [-], 2 * pairs / len(ids) (see :func:`contactPairs`)."""
	return 2.0 * len(contactPairs(ids)) / len(ids) if ids else float('nan')


def orderParameters(axes, reference=(0, 0, 1)):
	"""Orientational order of unit axis vectors (M, 3).

	:return: dict ``orderParameter`` = <P2(cos theta)> = <(3 cos^2 theta - 1)/2> with theta the angle to `reference` (1: all
	   along it, -1/2: all perpendicular, 0: isotropic); ``nematicOrder``: the largest eigenvalue of the tensor
	   Q = <3/2 n n - 1/2 I> (1: all parallel, ~0 isotropic, independent of the reference); ``director``: its
	   eigenvector; ``directorTilt``: the director's angle to `reference` [deg].
	"""
	axes = np.asarray(axes, dtype=float)
	reference = np.asarray(reference, dtype=float) / np.linalg.norm(reference)
	cosines = axes @ reference
	q = 1.5 * np.einsum('ni,nj->ij', axes, axes) / len(axes) - 0.5 * np.eye(3)
	eigenvalues, eigenvectors = np.linalg.eigh(q)
	director = eigenvectors[:, -1]
	return {
	        'orderParameter': float(np.mean(1.5 * cosines**2 - 0.5)),
	        'nematicOrder': float(eigenvalues[-1]),
	        'director': [float(x) for x in director],
	        'directorTilt': math.degrees(math.acos(min(1.0, abs(float(director @ reference))))),
	}


class ResultWriter:
	"""Outputs of one scenario run in the folder `out`.

	* :meth:`series` appends a row to ``<name>.csv`` (header from the first row's keys) and flushes it, so a killed
	  run keeps its time series;
	* :meth:`progress` prints step, simulated time, kinetic energy, elapsed wall time and the ETA;
	* :meth:`snapshot` writes ``vtk/particles_<step>.vtk`` (legacy VTK polydata: closed super-ellipsoid surface meshes,
	  clump members as sphere meshes, one point per pole, every edge shared by two polygons; cell data ``particle`` =
	  particle id and the vectors halfLengths, shapeIndices, velocity, angularVelocity, axis = local x in global
	  coordinates); :meth:`maybeSnapshot` does so when
	  ``vtkEvery`` steps have passed since the last one (checked whenever it is called);
	* :meth:`finish` writes ``result.json`` (``scenario``: the script's name, inputs, measured quantities, ``particles``, ``steps``, ``wallTime`` [s],
	  ``timePerStep`` [s]) as strict JSON: a quantity without a value (an :class:`Undefined`, or NaN) is null and
	  ``measured.undefined`` gives the reason and ``<name>.png`` plots of every series against its first column (matplotlib, Agg).
	"""

	def __init__(self, out, inputs, vtkEvery=0, meshResolution=(24, 48)):
		"""
		:param str out: output folder (created).
		:param inputs: the options (an argparse Namespace or a dict), stored under ``inputs`` in result.json.
		:param int vtkEvery: steps between VTK snapshots (0: none).
		:param meshResolution: (latitudes, longitudes) of the particle surface meshes.
		"""
		self.out = out
		os.makedirs(out, exist_ok=True)
		self.inputs = {k: _jsonValue(v) for k, v in (vars(inputs) if isinstance(inputs, argparse.Namespace) else dict(inputs)).items()}
		self.vtkEvery = int(vtkEvery)
		self.meshResolution = meshResolution
		self.start = time.time()
		self.startStep = O.iter
		self.lastSnapshot = None
		self.files = {}

	def series(self, name, **values):
		"""Append one row of `values` (numbers) to ``<out>/<name>.csv``; the first call fixes the columns."""
		if name not in self.files:
			handle = open(os.path.join(self.out, name + '.csv'), 'w')
			handle.write(','.join(values) + '\n')
			self.files[name] = (handle, list(values))
		handle, columns = self.files[name]
		handle.write(','.join(repr(float(values[c])) for c in columns) + '\n')
		handle.flush()

	def progress(self, fraction, ids, note=''):
		"""Print a progress line: step, simulated time [s], kinetic energy of `ids` [J], wall time, ETA from `fraction`
		(estimated share of the run done, in [0, 1]) and a free note."""
		elapsed = time.time() - self.start
		eta = elapsed * (1.0 - fraction) / fraction if fraction > 0 else float('nan')
		print("step %7d  t = %.4f s  Ek = %.3e J  wall %6.1f s  ETA %6.1f s  %s" % (O.iter, O.time, kineticEnergy(ids), elapsed, eta, note), flush=True)

	def maybeSnapshot(self, ids):
		"""Write a VTK snapshot of `ids` if vtkEvery > 0 and at least vtkEvery steps passed since the last one."""
		if self.vtkEvery > 0 and (self.lastSnapshot is None or O.iter - self.lastSnapshot >= self.vtkEvery):
			self.snapshot(ids)

	def snapshot(self, ids):
		"""Write ``<out>/vtk/particles_<step>.vtk`` with the surface meshes of the particles `ids`; return its path."""
		folder = os.path.join(self.out, 'vtk')
		os.makedirs(folder, exist_ok=True)
		path = os.path.join(folder, 'particles_%08d.vtk' % O.iter)
		meshes = [(i, _particleFields(O.bodies[i]), points, polygons) for i in ids for points, polygons in _surfaceMeshes(O.bodies[i], self.meshResolution)]
		_writeVtk(path, meshes)
		self.lastSnapshot = O.iter
		return path

	def finish(self, measured, ids):
		"""Write result.json (inputs, measured dict, particles = len(ids), steps, wallTime, timePerStep) and the plots;
		close the CSV files; return the result dict."""
		for handle, _ in self.files.values():
			handle.close()
		wallTime = time.time() - self.start
		steps = O.iter - self.startStep
		result = {
		        'scenario': os.path.splitext(os.path.basename(sys.argv[0]))[0] if sys.argv and sys.argv[0] else '',
		        'inputs': self.inputs,
		        'measured': _measuredJson(measured),
		        'particles': len(ids),
		        'steps': steps,
		        'wallTime': wallTime,
		        'timePerStep': wallTime / steps if steps else None,
		}
		with open(os.path.join(self.out, 'result.json'), 'w') as handle:
			json.dump(result, handle, indent=1, sort_keys=True, allow_nan=False)
		for name in self.files:
			_plotSeries(os.path.join(self.out, name + '.csv'), os.path.join(self.out, name + '.png'))
		return result


class Undefined:
	"""A measured quantity without a value in this run, and why: null in result.json, the reason under
	``measured.undefined``; printed as ``null (reason)``."""

	def __init__(self, reason):
		self.reason = reason

	def __str__(self):
		return 'null (%s)' % self.reason

	__repr__ = __str__


NOT_FINITE = 'not a finite number: computed from too few samples or from an undefined quantity'
"""The reason recorded for a NaN or infinite measured value that came without an Undefined."""


def _measuredJson(measured):
	"""The measured dict as strict JSON: Undefined and non-finite numbers become null, and ``undefined`` maps each
	such key to its reason (absent when every value is defined)."""
	values, reasons = {}, {}
	for key, value in measured.items():
		if isinstance(value, Undefined):
			values[key], reasons[key] = None, value.reason
			continue
		values[key] = _jsonValue(value)
		if _hasNonFinite(values[key]):
			values[key], reasons[key] = _finiteOrNone(values[key]), NOT_FINITE
	if reasons:
		values['undefined'] = reasons
	return values


def _hasNonFinite(value):
	if isinstance(value, float):
		return not math.isfinite(value)
	return isinstance(value, list) and any(_hasNonFinite(v) for v in value)


def _finiteOrNone(value):
	if isinstance(value, list):
		return [_finiteOrNone(v) for v in value]
	return None if isinstance(value, float) and not math.isfinite(value) else value


def formatMeasured(result, key):
	"""A measured value of a result for the printed summary: the value, or ``null (reason)``."""
	value = result['measured'][key]
	reason = result['measured'].get('undefined', {}).get(key)
	return 'null (%s)' % reason if reason else str(value)


def _jsonValue(value):
	"""A JSON-serialisable copy: tuples/vectors to lists, numpy scalars to floats."""
	if isinstance(value, (str, bool, int)) or value is None:
		return value
	if isinstance(value, dict):
		return {k: _jsonValue(v) for k, v in value.items()}
	try:
		return float(value)
	except TypeError:
		return [_jsonValue(v) for v in value]


def _surfaceMeshes(body, resolution):
	"""Closed surface meshes of a particle, global: (points, polygons) per super-ellipsoid or clump member, points
	(nLat - 1) nLon ring points of the interior latitudes then the two poles (one point each), polygons as index
	tuples (quads between rings, triangles around the poles), so that every edge is shared by exactly two polygons."""
	nLat, nLon = resolution
	eta = np.linspace(-math.pi / 2, math.pi / 2, nLat + 1)[1:-1]
	omega = np.linspace(-math.pi, math.pi, nLon, endpoint=False)
	if isinstance(body.shape, Superellipsoid):
		rings = np.array([[list(body.shape.surfacePoint(e, w)) for w in omega] for e in eta]).reshape(-1, 3)
		poles = np.array([list(body.shape.surfacePoint(-math.pi / 2, 0)), list(body.shape.surfacePoint(math.pi / 2, 0))])
		rotation = np.array(body.state.ori.toRotationMatrix())
		return [(np.array(body.state.pos) + np.vstack([rings, poles]) @ rotation.T, _closedGrid(nLat, nLon))]
	unit = np.stack(np.broadcast_arrays(np.cos(eta)[:, None] * np.cos(omega), np.cos(eta)[:, None] * np.sin(omega), np.sin(eta)[:, None]), axis=-1)
	sphere = np.vstack([unit.reshape(-1, 3), [[0, 0, -1], [0, 0, 1]]])
	members = [O.bodies[m] for m in body.shape.members] if body.isClump else [body]
	return [(np.array(m.state.pos) + m.shape.radius * sphere, _closedGrid(nLat, nLon)) for m in members]


def _closedGrid(nLat, nLon):
	"""Polygons of a latitude-longitude grid of nLat - 1 rings of nLon points closed by two pole points (the last two)."""
	rings = nLat - 1
	south, north = rings * nLon, rings * nLon + 1
	at = lambda j, k: j * nLon + k % nLon
	polygons = [(at(j, k), at(j, k + 1), at(j + 1, k + 1), at(j + 1, k)) for j in range(rings - 1) for k in range(nLon)]
	polygons += [(south, at(0, k + 1), at(0, k)) for k in range(nLon)]
	polygons += [(north, at(rings - 1, k), at(rings - 1, k + 1)) for k in range(nLon)]
	return polygons


def _particleFields(body):
	"""Per-particle cell fields of the VTK snapshot: name -> (kind, values)."""
	state = body.state
	shape = body.shape if isinstance(body.shape, Superellipsoid) else None
	return {
	        'halfLengths': ('VECTORS', list(shape.halfLengths) if shape else [0.0, 0.0, 0.0]),
	        'shapeIndices': ('VECTORS', list(shape.shapeIndices) + [0.0] if shape else [0.0, 0.0, 0.0]),
	        'velocity': ('VECTORS', list(state.vel)),
	        'angularVelocity': ('VECTORS', list(state.angVel)),
	        'axis': ('VECTORS', list(state.ori * Vector3(1, 0, 0))),
	}


def _writeVtk(path, meshes):
	"""Legacy ASCII VTK polydata of closed particle meshes [(particle id, fields, points, polygons)], cell data: the
	particle id and its fields (shapeIndices padded with 0, zero halfLengths for clumps and spheres)."""
	counts = [len(points) for _, _, points, _ in meshes]
	offsets = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(int) if meshes else []
	cells = sum(len(polygons) for _, _, _, polygons in meshes)
	with open(path, 'w') as handle:
		handle.write("# vtk DataFile Version 3.0\nparticles at step %d, t = %.9g s\nASCII\nDATASET POLYDATA\n" % (O.iter, O.time))
		handle.write("POINTS %d double\n" % sum(counts))
		for _, _, points, _ in meshes:
			np.savetxt(handle, points, fmt='%.9g')
		handle.write("POLYGONS %d %d\n" % (cells, sum(len(p) + 1 for _, _, _, polygons in meshes for p in polygons)))
		for offset, (_, _, _, polygons) in zip(offsets, meshes):
			handle.write(''.join("%d %s\n" % (len(p), ' '.join(str(offset + v) for v in p)) for p in polygons))
		handle.write("CELL_DATA %d\nSCALARS particle int 1\nLOOKUP_TABLE default\n" % cells)
		handle.write(''.join(("%d\n" % i) * len(polygons) for i, _, _, polygons in meshes))
		for name in (meshes[0][1] if meshes else {}):
			handle.write("VECTORS %s double\n" % name)
			handle.write(''.join(("%.9g %.9g %.9g\n" % tuple(fields[name][1])) * len(polygons) for _, fields, _, polygons in meshes))


def _plotSeries(csvPath, pngPath):
	"""Plot every column of a CSV file against its first column, one panel per column, into a PNG."""
	import matplotlib
	matplotlib.use('Agg')
	import matplotlib.pyplot as plt
	with open(csvPath) as handle:
		columns = handle.readline().strip().split(',')
	data = np.loadtxt(csvPath, delimiter=',', skiprows=1, ndmin=2)
	if len(data) == 0 or len(columns) < 2:
		return
	figure, panels = plt.subplots(len(columns) - 1, 1, sharex=True, figsize=(6, 1.8 * (len(columns) - 1) + 0.6), squeeze=False)
	for k, panel in enumerate(panels[:, 0], start=1):
		panel.plot(data[:, 0], data[:, k])
		panel.set_ylabel(columns[k])
	panels[-1, 0].set_xlabel(columns[0])
	figure.tight_layout()
	figure.savefig(pngPath, dpi=100)
	plt.close(figure)
