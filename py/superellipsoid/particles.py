"""Particles of the scenario scripts, the same for both models: volume, material, creation, random placement."""
import math
import random

import numpy as np

from yade import O
from yade.minieigenHP import Quaternion, Vector3
from yade.wrapper import FrictMat, Superellipsoid

from .bodies import polySuperellipsoid, polySuperellipsoidShape, superellipsoid
from .multisphere import multisphere
from .shapeerror import multisphereShapeError
from .measures import supportValues


def particleVolume(options, solid=False):
	"""Volume [m^3] of one particle of the options' model.

	:param options: the result of :func:`parseOptions` (``model``, ``halfLengths``, ``shapeIndex``, ``spheres``).
	:param bool solid: for ms, the volume of the union of the member spheres (quadrature, relative precision about
	   1e-5) instead of the nominal ellipsoid volume; se is the same either way.
	:return: the exact super-ellipsoid volume (se), the ellipsoid's volume (ms, nominal) or the clump's (ms, solid).
	"""
	if options.model == 'se' and getattr(options, 'polyHalfLengths', None):
		return polySuperellipsoidShape(options.polyHalfLengths, (options.shapeIndex, options.shapeIndex)).volume()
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
	        FrictMat(density=options.density, young=options.young, poisson=options.poisson, frictionAngle=math.atan(options.friction), label='particles')
	)


def addParticle(model, center, orientation, options, material):
	"""Append one particle to the scene; return its id (the super-ellipsoid body's or the clump's).

	:param str model: 'se' or 'ms'.
	:param center: centre [m]; :param orientation: Quaternion or (w, x, y, z), local to global.
	:param options: the result of :func:`parseOptions` (halfLengths, shapeIndex, spheres).
	:param material: material id, label or instance (see ``yade.utils.sphere``).
	"""
	if model == 'se' and getattr(options, 'polyHalfLengths', None):
		return O.bodies.append(polySuperellipsoid(center, options.polyHalfLengths, (options.shapeIndex, options.shapeIndex), orientation, material))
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
			clearance = supportValues(rotations[:n], half, shapeIndices,
			                          directions) + supportValues(np.repeat(rotation[None], n, axis=0), half, shapeIndices, directions)
			if np.all(distance > clearance + gap):
				centres[n], rotations[n] = centre, rotation
				orientations.append(orientation)
				break
		else:
			raise RuntimeError(
			        "randomPlacement: no room for particle %d of %d in the region %s - %s after %d attempts" %
			        (n + 1, count, lower, upper, attempts)
			)
	return centres, orientations


def randomPlacementInColumn(count, half, shapeIndices, lower, upper, rng, gap=0.0, growth=1.25, tries=10):
	""":func:`randomPlacement` in the box [lower, upper], whose top is raised by the factor `growth` of its height
	until all `count` particles fit: the non-overlap test is conservative, and elongated particles (aspect 3) jam
	random sequential addition well below the scenarios' 20 % fill. Return (centres, orientations, top z [m])."""
	lower, upper = np.asarray(lower, dtype=float), np.array(upper, dtype=float)
	for attempt in range(tries):
		try:
			centres, orientations = randomPlacement(count, half, shapeIndices, lower, upper, rng, gap)
			return centres, orientations, float(upper[2])
		except RuntimeError:
			if attempt == tries - 1:
				raise
			upper[2] = lower[2] + growth * (upper[2] - lower[2])


def seedGenerators(seed):
	"""Seed Python's `random` (the builders' colours) and return a numpy Generator for the scene's randomness."""
	random.seed(seed)
	return np.random.default_rng(seed)
