"""Shape error of the multi-sphere approximation (:func:`superellipsoid.multisphere.multisphereMembers`) of an
ellipsoid: volume error, two-sided surface (Hausdorff) deviation and captured aspect ratio (numpy only, no YADE)."""
import math

import numpy as np

from .multisphere import INSIDE_TOLERANCE, checkedHalfLengths, ellipsoidVolume, unionVolume, multisphereMembers


def multisphereShapeError(halfLengths, nSpheres, volumeGrid=600, surfaceGrid=(90, 180)):
	"""Deviation of the multi-sphere approximation (:func:`multisphereMembers`) from the ellipsoid.

	:param halfLengths: half-lengths (a, b, c) [m], finite and > 0.
	:param int nSpheres: number of member spheres N >= 1.
	:param int volumeGrid: the union's volume is integrated exactly along lines parallel to the longest axis,
	   on a volumeGrid x volumeGrid midpoint grid of lines across the clump's bounding box.
	:param surfaceGrid: (n_theta, n_phi) spherical-angle grid on the ellipsoid and on every member, whose local
	   maxima of the distance are refined by pattern search to 1e-6 rad; creases of the distance (points equally
	   near two members) and the circles where members meet are searched separately, 720 angles per circle
	   refined to 1e-9 rad. Every value is the exact distance of a surface point, so the results are lower
	   bounds; with the default grids they agree to 1e-6 with grids twice as fine.
	:return: a dict (lengths relative to the smallest half-length c, dimensionless):

	   * ``volumeError``: V_union / V_ellipsoid - 1 (negative when the members are inscribed);
	   * ``volumePrecision``: error |V_quadrature / V - 1| of the same quadrature applied to the ellipsoid itself,
	     an estimate of the uncertainty of ``volumeError`` (about 1e-5 for the default grid);
	   * ``ellipsoidToClump``: largest distance from an ellipsoid surface point to the clump surface / c;
	   * ``clumpToEllipsoid``: largest distance from an exposed clump surface point to the ellipsoid surface / c;
	   * ``hausdorff``: the larger of the two (Hausdorff distance between the surfaces / c);
	   * ``halfExtents``: the clump's half-extents along the local x, y, z axes [m];
	   * ``aspectRatio``: largest / smallest clump half-extent; ``ellipsoidAspectRatio``: the same for (a, b, c).

	Distances from the ellipsoid to the clump use the signed distance of a union of spheres, min_i(|p-c_i|-r_i),
	exact for points outside the clump, which all ellipsoid points are (up to rounding) when the members are
	inscribed (prolate chains) or when there is a single member; where ring members of a flat ellipsoid stick out,
	an ellipsoid point inside the clump counts with its depth in the deepest member, a lower bound of its distance
	to the clump's surface (the exposed clump surface's distance to the ellipsoid, ``clumpToEllipsoid``, is exact).
	"""
	h = checkedHalfLengths(halfLengths)
	centres, radii = multisphereMembers(h, nSpheres)
	halfExtents = (np.abs(centres) + radii[:, None]).max(axis=0)
	volume, volumePrecision = unionVolume(centres, radii, h, volumeGrid)
	ellipsoidToClump = _ellipsoidToClumpDistance(centres, radii, h, surfaceGrid)
	clumpToEllipsoid = _clumpToEllipsoidDistance(centres, radii, h, surfaceGrid)
	return {
	        'nSpheres': len(radii),
	        'volumeError': volume / ellipsoidVolume(h) - 1.0,
	        'volumePrecision': volumePrecision,
	        'ellipsoidToClump': ellipsoidToClump / h.min(),
	        'clumpToEllipsoid': clumpToEllipsoid / h.min(),
	        'hausdorff': max(ellipsoidToClump, clumpToEllipsoid) / h.min(),
	        'halfExtents': tuple(halfExtents),
	        'aspectRatio': halfExtents.max() / halfExtents.min(),
	        'ellipsoidAspectRatio': h.max() / h.min(),
	}


def distanceToEllipsoidSurface(points, halfLengths):
	"""Unsigned distance [m] from points to the surface of the ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1.

	:param points: (M, 3) array of points [m] in the ellipsoid's local frame (inside or outside).
	:param halfLengths: half-lengths (a, b, c) [m], finite and > 0.
	:return: (M,) array of distances [m], exact up to rounding.

	Coordinates along equal half-lengths are merged into one radial coordinate (the nearest point lies in the
	same meridian plane), then the nearest point x_i = e_i^2 y_i / (e_i^2 + t) of the remaining distinct axes
	e_1 > ... > e_k is found by bisection of the Lagrange multiplier t in (-e_k^2, e_1 |y|], the component along
	e_k being taken from the surface equation (which also covers points on the plane y_k = 0).
	"""
	h = checkedHalfLengths(halfLengths)
	y = np.abs(np.asarray(points, dtype=float).reshape(-1, 3))
	semiAxes = np.unique(h)[::-1]
	z = np.stack([np.linalg.norm(y[:, h == e], axis=1) for e in semiAxes], axis=1)
	if len(semiAxes) == 1:
		return np.abs(z[:, 0] - semiAxes[0])
	lower = np.full(len(z), -semiAxes[-1]**2)
	upper = semiAxes[0] * np.linalg.norm(z, axis=1)
	with np.errstate(divide='ignore'):
		for _ in range(64):
			t = 0.5 * (lower + upper)
			ratio = np.divide(semiAxes * z, semiAxes**2 + t[:, None], out=np.zeros_like(z), where=z > 0)
			tooLow = (ratio**2).sum(axis=1) > 1.0
			lower = np.where(tooLow, t, lower)
			upper = np.where(tooLow, upper, t)
	t = 0.5 * (lower + upper)
	nearest = semiAxes[:-1]**2 * z[:, :-1] / (semiAxes[:-1]**2 + t[:, None])
	lastSquared = np.maximum(0.0, 1.0 - ((nearest / semiAxes[:-1])**2).sum(axis=1))
	nearest = np.column_stack([nearest, semiAxes[-1] * np.sqrt(lastSquared)])
	return np.linalg.norm(z - nearest, axis=1)


def _unitVectors(angles):
	"""Unit vectors (M, 3) of spherical angles (M, 2) = (theta from +z, phi about z) [rad]."""
	theta, phi = angles[:, 0], angles[:, 1]
	return np.column_stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)])


def _ellipsoidToClumpDistance(centres, radii, h, grid):
	"""Largest distance [m] from the ellipsoid surface to the clump surface (see multisphereShapeError).

	The distance min_i(|p-c_i|-r_i) peaks either where one sphere is nearest (smooth maxima, found on the angle
	grid) or on a crease where two spheres i, j are equally near. A crease point at distance delta lies on the
	circle where the spheres (c_i, r_i+delta) and (c_j, r_j+delta) meet, so each crease is searched as a function
	of the angle on that circle, delta being found by bisection so that the circle point is on the ellipsoid.
	"""

	def distance(angles, _surface):
		points = h * _unitVectors(angles)
		return np.abs(_sphereGaps(points, centres, radii).min(axis=-1))

	pairs = _spherePairs(centres, radii)

	def creaseDistance(omega):
		lower = np.broadcast_to(np.maximum(0.0, 0.5 * (pairs['distance'] - pairs['radiusI'] - pairs['radiusJ']))[:, None], omega.shape)
		upper = np.full(omega.shape, 4.0 * h.max())
		crosses = _ellipsoidFunction(_circlePoints(pairs, upper, omega)[0], h) > 0
		for _ in range(50):
			delta = 0.5 * (lower + upper)
			points, exists = _circlePoints(pairs, delta, omega)
			outside = ~exists | (_ellipsoidFunction(points, h) > 0)
			lower, upper = np.where(outside, lower, delta), np.where(outside, delta, upper)
		delta = 0.5 * (lower + upper)
		points, exists = _circlePoints(pairs, delta, omega)
		nearest = np.all(_sphereGaps(points, centres, radii) >= delta[..., None] - INSIDE_TOLERANCE * h.max(), axis=-1)
		return np.where(crosses & exists & nearest, delta, -np.inf)

	return max(_maximumOverAngles(distance, grid), _maximumOverCircles(creaseDistance, len(pairs['radiusI'])))


def _clumpToEllipsoidDistance(centres, radii, h, grid):
	"""Largest distance [m] from the exposed surface of the union of spheres to the ellipsoid surface.

	Searched on each member's exposed surface (angle grid) and on the circles where two members meet, which bound
	the exposed surfaces.
	"""
	tolerance = INSIDE_TOLERANCE * h.max()

	def exposedDistance(angles, member):
		points = centres[member] + radii[member, None] * _unitVectors(angles)
		gaps = _sphereGaps(points, centres, radii)
		gaps[np.arange(len(member)), member] = np.inf
		return np.where(np.all(gaps >= -tolerance, axis=-1), distanceToEllipsoidSurface(points, h), -np.inf)

	pairs = _spherePairs(centres, radii)

	def circleDistance(omega):
		points, exists = _circlePoints(pairs, np.zeros(omega.shape), omega)
		exposed = exists & np.all(_sphereGaps(points, centres, radii) >= -tolerance, axis=-1)
		return np.where(exposed, distanceToEllipsoidSurface(points.reshape(-1, 3), h).reshape(omega.shape), -np.inf)

	return max(_maximumOverAngles(exposedDistance, grid, len(radii)), _maximumOverCircles(circleDistance, len(pairs['radiusI'])))


def _sphereGaps(points, centres, radii):
	"""|p - c_k| - r_k [m] for points (..., 3) and all spheres k: shape (..., K)."""
	return np.linalg.norm(points[..., None, :] - centres, axis=-1) - radii


def _ellipsoidFunction(points, h):
	"""x^2/a^2 + y^2/b^2 + z^2/c^2 - 1 for points (..., 3): negative inside the ellipsoid."""
	return ((points / h)**2).sum(axis=-1) - 1.0


def _spherePairs(centres, radii):
	"""Geometry of all pairs i < j of non-concentric spheres: a dict of arrays over pairs (see _circlePoints)."""
	i, j = np.triu_indices(len(radii), k=1)
	axis = centres[j] - centres[i]
	distance = np.linalg.norm(axis, axis=1)
	keep = distance > 0
	i, j, axis, distance = i[keep], j[keep], axis[keep], distance[keep]
	axis = axis / distance[:, None]
	helper = np.where(np.abs(axis[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
	u = np.cross(axis, helper)
	u /= np.linalg.norm(u, axis=1)[:, None]
	return {'centreI': centres[i], 'radiusI': radii[i], 'radiusJ': radii[j], 'distance': distance, 'axis': axis, 'u': u, 'v': np.cross(axis, u)}


def _circlePoints(pairs, delta, omega):
	"""Points (P, M, 3) at angles omega (P, M) [rad] on the circles where the spheres of each pair, dilated by
	delta (P, M) [m], meet, and whether each circle exists (P, M)."""
	r1 = pairs['radiusI'][:, None] + delta
	r2 = pairs['radiusJ'][:, None] + delta
	d = pairs['distance'][:, None]
	along = (d * d + r1 * r1 - r2 * r2) / (2.0 * d)
	circleRadiusSquared = r1 * r1 - along * along
	circleRadius = np.sqrt(np.maximum(0.0, circleRadiusSquared))
	points = (
	        pairs['centreI'][:, None, :] + along[..., None] * pairs['axis'][:, None, :] + circleRadius[..., None] *
	        (np.cos(omega)[..., None] * pairs['u'][:, None, :] + np.sin(omega)[..., None] * pairs['v'][:, None, :])
	)
	return points, circleRadiusSquared >= 0


def _maximumOverCircles(function, nCircles, nSamples=720, levels=10):
	"""Maximum of function(omega (nCircles, M)) -> (nCircles, M) over the angle on each circle (-inf: invalid).

	Samples nSamples angles per circle, then refines around each circle's best sample: 21 angles over +-2
	spacings, spacing divided by 5, for the given number of levels (final spacing ~ 1e-9 rad).
	"""
	if nCircles == 0:
		return -np.inf
	omega = np.tile(2.0 * math.pi * np.arange(nSamples) / nSamples, (nCircles, 1))
	values = function(omega)
	best = omega[np.arange(nCircles), values.argmax(axis=1)]
	bestValue = values.max(axis=1)
	spacing = 2.0 * math.pi / nSamples
	for _ in range(levels):
		trial = best[:, None] + spacing * np.linspace(-2.0, 2.0, 21)
		trialValue = function(trial)
		choice = trialValue.argmax(axis=1)
		improved = trialValue[np.arange(nCircles), choice] > bestValue
		best = np.where(improved, trial[np.arange(nCircles), choice], best)
		bestValue = np.maximum(bestValue, trialValue[np.arange(nCircles), choice])
		spacing /= 5.0
	return float(bestValue.max())


def _maximumOverAngles(function, grid, nSurfaces=1, nStarts=12, finalStep=1e-6, maxIterations=400):
	"""Maximum of function(angles (M, 2), surface (M,)) -> (M,) over the directions of nSurfaces surfaces.

	Evaluates a (grid[0]+1) x grid[1] grid of (theta in [0, pi], phi in [0, 2 pi)) on every surface, takes the
	nStarts largest local maxima of each and refines them by pattern search (moves to the best point of a 5 x 5
	stencil of +-2 steps, halves the step when none is better, until finalStep [rad] or maxIterations); angles are
	not bounded since any (theta, phi) is a direction. Values -inf mark invalid points.
	"""
	nTheta, nPhi = grid
	theta, phi = np.meshgrid(np.linspace(0.0, math.pi, nTheta + 1), 2.0 * math.pi * np.arange(nPhi) / nPhi, indexing='ij')
	angles = np.column_stack([theta.ravel(), phi.ravel()])
	surfaces = np.repeat(np.arange(nSurfaces), len(angles))
	values = function(np.tile(angles, (nSurfaces, 1)), surfaces).reshape(nSurfaces, nTheta + 1, nPhi)
	padded = np.pad(values, ((0, 0), (1, 1), (0, 0)), mode='edge')
	isPeak = np.isfinite(values)
	for dTheta in (-1, 0, 1):
		for dPhi in (-1, 0, 1):
			isPeak &= values >= np.roll(padded, (dTheta, dPhi), axis=(1, 2))[:, 1:-1]
	peakValues = np.where(isPeak, values, -np.inf).reshape(nSurfaces, -1)
	peaks = np.argsort(-peakValues, axis=1)[:, :nStarts]
	surface = np.repeat(np.arange(nSurfaces), peaks.shape[1])
	bestValue = peakValues[surface, peaks.ravel()]
	keep = np.isfinite(bestValue)
	if not keep.any():
		return -np.inf
	surface, bestValue, best = surface[keep], bestValue[keep], angles[peaks.ravel()[keep]]
	stencil = np.stack(np.meshgrid(np.arange(-2, 3), np.arange(-2, 3), indexing='ij'), axis=-1).reshape(-1, 2)
	step = np.tile([math.pi / nTheta, 2.0 * math.pi / nPhi], (len(best), 1))
	for _ in range(maxIterations):
		active = step.max(axis=1) > finalStep
		if not active.any():
			break
		trial = best[active, None, :] + stencil * step[active, None, :]
		trialValue = function(trial.reshape(-1, 2), np.repeat(surface[active], len(stencil))).reshape(len(trial), len(stencil))
		choice = trialValue.argmax(axis=1)
		choiceValue = trialValue[np.arange(len(trial)), choice]
		improved = choiceValue > bestValue[active]
		best[active] = np.where(improved[:, None], trial[np.arange(len(trial)), choice], best[active])
		bestValue[active] = np.maximum(bestValue[active], choiceValue)
		step[active] = np.where(improved[:, None], step[active], 0.5 * step[active])
	return float(bestValue.max())
