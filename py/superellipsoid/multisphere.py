"""Multi-sphere (clump) approximations of ellipsoids, after You & Zhao (2018, Powder Technology).

An ellipsoid with half-lengths (a, b, c) (shape indices 2, 2 of :yref:`Superellipsoid`) is approximated by a
YADE clump of N overlapping spheres. Functions:

* :func:`multisphereMembers` -- member centres and radii in the ellipsoid's local frame (numpy only);
* :func:`multisphere` -- appends the clump to ``O.bodies`` with the exact ellipsoid mass and inertia (needs YADE);
* the analysis of the construction's error (volume, Hausdorff distance, aspect ratio) is
  :func:`superellipsoid.shapeerror.multisphereShapeError` (numpy only).

Only :func:`multisphere` imports YADE (when called), so the geometry can be used with plain Python.

Construction
------------
Sort the half-lengths a >= b >= c (a along the ellipsoid's longest local axis, b along the middle one; equal
half-lengths keep their local-axis order). All members are centred in the plane of the two longest axes.

* N = 1: the volume-equivalent sphere, radius (abc)^(1/3), at the centre (it is not inscribed).
* b = c (one long axis, prolate): a chain of *inscribed* spheres on the long axis. The centres of the largest
  spheres inscribed in the spheroid lie on the segment |x| <= A = (a^2-c^2)/a; at normalised position u = x/A the
  largest inscribed radius (the distance to the surface) is r(u) = c sqrt(1 - (1 - c^2/a^2) u^2), so each member
  touches the surface from inside, the end members at u = +-1 touch the poles +-a with the osculating radius
  c^2/a and the central one (radius c) touches the whole equator. Symmetric about the centre; odd N has a member
  at the centre, even N has none and then misses the equator by c - r(u_1).
* b > c (oblate a = b > c, or triaxial): a central member of radius c when N is odd and the other 2M members on
  K concentric rings at angles phi = 2 pi j / n_k. A ring member centred at distance s from the centre, in a
  direction where the rim (the ellipsoid's outline in the plane) lies at distance R, has the ellipsoid's *local
  half-thickness* there times a scale lambda: r = lambda c sqrt(1 - s^2/R^2); the outer ring's members reach the
  rim (s + r = R), the inner rings are at the spacing rule's fractions of that s. Inscribed spheres leave a flat
  ellipsoid mostly empty between the rings (17 inscribed spheres missed 21 % of the volume at aspect 0.5); spheres
  of the local thickness fill it and stick out a little where the surface slopes. lambda = 1 unless the union of
  the members then holds more than the ellipsoid's volume; lambda < 1 is then set (bisection, volume quadrature of
  THICKNESS_VOLUME_GRID lines per side) so that the volumes are equal. Measured against the inscribed rings
  (``scripts/multisphere_table.py``): at aspect 0.5 and N = 17 the volume error went from -21 % to -1.2 % and the
  Hausdorff distance from 0.52 c to 0.15 c, and both errors decrease with N for the flat shapes of the table.
  Ring counts: even (so the layout is mirror-symmetric about both long axes), roughly proportional to the ring
  radius, K the integer nearest to the solution of pi K (K + 1) = 2M; when a > b the outer ring holds a multiple
  of 4 members (2M >= 4) so that it reaches +-a and +-b (a spheroid's ring has no preferred direction and keeps
  its proportional count: 6 + 10 gave a smaller Hausdorff distance than 4 + 12 for 17 members at aspects 0.5
  and 0.67).
* a = b = c (a sphere) with N > 1 is refused: one sphere represents it exactly.

Spacing rule: the positive positions along the long axis (chain) or the ring radii are equally spaced in the
normalised medial coordinate, ending at 1 (the member touching the pole or the rim): j/k for j = 0..k with a
central member, (j - 1/2)/(k - 1/2) for j = 1..k without one. Of the power maps u = (j/k)^p with p = 0.8 ... 2
(denser near the poles for p < 1), p = 1 gave the smallest surface deviation for most of the paper's prolate
shapes with N >= 9. With N = 3 (and N = 5 when b > c) the end members do not overlap the central one when a is
much larger than c.

The clump's axis-aligned extents are the ellipsoid's along +-a (always) and +-c (odd N); along +-b too for
prolate chains of odd N >= 3 and for triaxial rings of odd N >= 5. Prolate chains are inscribed up to rounding
(relative 1e-12).

YADE clump machinery (YADE 2023.02a: core/Clump.cpp, py/wrapper/yadeWrapper.cpp)
------------------------------------------------------------------------------
* ``O.bodies.appendClumped(bodies, discretization)`` calls ``Clump::updateProperties``. With discretization = 0
  it sums the member spheres' masses and inertia tensors, overlaps counted repeatedly; with discretization > 0
  and overlapping members it integrates the union on a grid of cells of size (shortest box edge)/discretization,
  whose centroid and axes depend on the grid and are not exactly symmetric. Neither gives the ellipsoid's values.
* The clump's position is the mass centroid of that sum and its orientation is the eigenvector frame of the
  summed inertia tensor (Eigen's SelfAdjointEigenSolver, last column flipped to make it right-handed). The
  eigenvalues come out in *ascending* order, so clump-local x is the axis of the smallest moment -- the
  ellipsoid's longest axis -- whatever the ellipsoid's local axis order: the clump's frame is the ellipsoid's
  frame up to a signed permutation of axes, and, for equal moments, any basis of the degenerate plane.
  The members' positions relative to the clump are stored in that frame (``Clump.members`` is hidden from
  Python, it cannot be reset), so the clump's orientation cannot be set to the ellipsoid's orientation itself
  without moving the members.
* A clump of one member skips all this: it copies the member's position, orientation, mass and inertia and
  leaves ``Body.aspherical`` unset.
* Nothing recomputes the values later: NewtonIntegrator only reads ``State.mass`` and ``State.inertia`` (the
  aspherical integrator uses them as principal moments about the clump-local axes); O.save/O.load serialise
  them and ``Scene::postLoad`` does not call updateProperties. Only explicit calls do:
  ``O.bodies.updateClumpProperties``, ``addToClump``, ``releaseFromClump``, ``clump``, ``deleteClumpMember``.

:func:`multisphere` therefore builds the clump with discretization = 0 from a layout that is symmetric about the
ellipsoid's three planes (so the summed tensor is diagonal in the ellipsoid's axes, up to rounding, and its
centroid is the ellipsoid's centre) and then replaces YADE's frame and values:

* orientation: the ellipsoid's frame with its axes permuted (and signed) to match YADE's frame, provided that this
  leaves the members in place (within FRAME_TOLERANCE): always when YADE's frame is the ellipsoid's up to
  rounding, and for a single member or members on one line (then YADE's frame may be any rotation about the
  line). Otherwise -- YADE picked an arbitrary basis of a plane of equal moments, e.g. for rings in an oblate
  ellipsoid, where the ellipsoid's moments are equal too -- YADE's frame is kept;
* inertia: the ellipsoid's principal moments about the clump's axes, inertia_i = e_i . J e_i, with J the
  ellipsoid's inertia tensor and e_i the clump's i-th axis (exactly the permuted moments in the first case); J
  must be diagonal in the clump's frame (relative FRAME_TOLERANCE), which holds unless the sphere sum has equal
  moments where the ellipsoid has not (then RuntimeError, and the bodies are removed again);
* mass: the ellipsoid's; ``Body.aspherical`` is set (unless the ellipsoid is a sphere), also for one member;
  ``refPos``/``refOri`` are set to the final position and orientation.
"""
import functools
import itertools
import math
import numbers

import numpy as np

INSIDE_TOLERANCE = 1e-12
"""Relative tolerance (to the largest half-length) for a member sphere to count as inside the ellipsoid."""

FRAME_TOLERANCE = 1e-9
"""Relative tolerance of the clump's frame: largest displacement of a member (relative to the largest half-length)
by aligning the frame with the ellipsoid's axes, largest off-diagonal term of the ellipsoid's inertia tensor in
the frame (relative to the largest moment). YADE's frame itself is only accurate to about 1e-16 (d/L)^2 rad for a
clump of size L at a distance d from the origin (the inertia is summed about the origin, then shifted)."""

THICKNESS_VOLUME_GRID = 150
"""Lines per side of the volume quadrature that sets the ring members' scale (relative error ~1e-4)."""

MIN_THICKNESS_SCALE = 0.7
"""Smallest scale of the ring members' radii relative to the local half-thickness (the bisection's lower end)."""


def multisphereMembers(halfLengths, nSpheres):
	"""Member spheres of the multi-sphere approximation of an ellipsoid, in the ellipsoid's local frame.

	:param halfLengths: half-lengths (a, b, c) [m] along the local x, y, z axes, finite and > 0.
	:param int nSpheres: number of member spheres N >= 1 (N > 1 is refused for a sphere, a = b = c).
	:return: ``(centres, radii)``: an (N, 3) array of centres [m] and an (N,) array of radii [m], both in the
	   ellipsoid's local frame (origin at its centre). The construction is described in the module's docstring.
	:raise TypeError, ValueError: on bad input.
	"""
	h = checkedHalfLengths(halfLengths)
	n = _sphereCount(nSpheres)
	if n == 1:
		return np.zeros((1, 3)), np.array([np.prod(h)**(1.0 / 3.0)])
	if h.min() == h.max():
		raise ValueError("a sphere (equal half-lengths %r) is represented exactly by nSpheres=1, got nSpheres=%d" % (tuple(h), n))
	axes = np.argsort(-h, kind='stable')
	a, b, c = h[axes]
	inPlane, radii = _chainMembers(a, c, n) if b == c else _ringMembers(a, b, c, n)
	centres = np.zeros((n, 3))
	centres[:, axes[0]] = inPlane[:, 0]
	centres[:, axes[1]] = inPlane[:, 1]
	return centres, radii.copy()


def multisphere(center, halfLengths, nSpheres, orientation=(1, 0, 0, 0), material=-1, fixed=False, color=None):
	"""Append to ``O.bodies`` a clump of ``nSpheres`` spheres approximating an ellipsoid; return the clump's id.

	The members (``yade.utils.sphere``, construction of :func:`multisphereMembers`) are appended first, then the
	clump body. The clump's mass is the ellipsoid's, rho*4/3*pi*abc, and its inertia the ellipsoid's principal
	moments (rho*V*(b^2+c^2)/5, ...), both from the material density rho via
	``Superellipsoid(halfLengths, shapeIndices=(2, 2)).volume()`` and ``.principalInertia(rho)``.

	The clump's frame is the one YADE gives it, its principal axes ordered by ascending moment: ``state.ori`` is
	``orientation`` composed with a signed permutation of the ellipsoid's local axes (clump-local x is the longest
	axis) -- or, when YADE picked a basis of a plane of equal moments (rings in an oblate ellipsoid), rotated about
	the remaining axis -- and ``state.inertia`` holds the ellipsoid's moments about those axes: the inertia tensor
	in the global frame is the ellipsoid's. Do not call ``O.bodies.updateClumpProperties`` (or ``addToClump``,
	``releaseFromClump``) on the clump: they recompute and replace these values (see the module docstring).

	:param Vector3 center: centre of the ellipsoid [m].
	:param Vector3 halfLengths: half-lengths (a, b, c) [m] along the ellipsoid's local x, y, z axes, each > 0.
	:param int nSpheres: number of member spheres, >= 1 (1 for a sphere).
	:param orientation: rotation from the ellipsoid's local to the global frame, a Quaternion or (w, x, y, z).
	:param material: as in ``yade.utils.sphere`` (id, label, Material instance or callable, -1: the last defined
	   or a default FrictMat); all members share one material instance.
	:param bool fixed: block all degrees of freedom of the clump.
	:param Vector3 color: normalized RGB of all members; one random colour if None.
	:return: the clump's body id (its members are ``O.bodies[id].shape.members``).
	:raise TypeError, ValueError: on bad input, before anything is added to the scene.
	:raise RuntimeError: if YADE's principal axes of the members do not diagonalise the ellipsoid's inertia
	   (not met with the constructions of this module; the bodies are removed again).
	"""
	import random
	from yade import utils
	from yade.minieigenHP import Matrix3, Quaternion, Vector3
	from yade.wrapper import Omega, Superellipsoid
	from .bodies import _material, _orientation, _vector
	center = _vector(center, 3, 'center')
	material = _material(material)  # a density > 0 (YADE's clump asserts a positive mass), a FrictMat
	orientation = _orientation(orientation)
	halfLengths = checkedHalfLengths(halfLengths)
	color = _vector(color, 3, 'color') if color is not None else Vector3(random.random(), random.random(), random.random())
	localCentres, radii = multisphereMembers(halfLengths, nSpheres)
	members = []
	for localCentre, radius in zip(localCentres, radii):
		position = center + orientation * Vector3(*localCentre)
		members.append(utils.sphere(position, float(radius), color=color, material=members[0].mat if members else material))
	shape = Superellipsoid(halfLengths=Vector3(*halfLengths), shapeIndices=(2, 2))
	density = members[0].mat.density
	clumpId, _ = Omega().bodies.appendClumped(members, discretization=0)
	state = Omega().bodies[clumpId].state
	memberOffsets = np.array([list(member.state.pos - state.pos) for member in members])
	try:
		rotation, state.inertia = _clumpFrameAndInertia(
		        np.array(shape.principalInertia(density)), _rotationMatrix(orientation), _rotationMatrix(state.ori), memberOffsets,
		        FRAME_TOLERANCE * halfLengths.max()
		)
	except RuntimeError:
		Omega().bodies.erase(clumpId, True)
		raise
	state.ori = Quaternion(Matrix3(*rotation.ravel())).normalized()
	state.mass = density * shape.volume()
	state.refPos, state.refOri = state.pos, state.ori
	state.blockedDOFs = 'xyzXYZ' if fixed else ''
	Omega().bodies[clumpId].material = members[0].mat  # yade.mpy's merge reads every body's material (YADE's clumps have none)
	Omega().bodies[clumpId].aspherical = bool(halfLengths.min() != halfLengths.max())
	return clumpId


def checkedHalfLengths(value):
	"""Half-lengths as a float array of 3 finite positive numbers; TypeError/ValueError otherwise."""
	if isinstance(value, (str, bytes)):
		raise TypeError("halfLengths must be a sequence of 3 numbers, got %r" % (value,))
	try:
		h = np.array([float(x) for x in value])
	except TypeError:
		raise TypeError("halfLengths must be a sequence of 3 numbers, got %r" % (value,)) from None
	except ValueError:
		raise ValueError("halfLengths must contain numbers, got %r" % (value,)) from None
	if h.shape != (3,):
		raise ValueError("halfLengths must have 3 components, got %d: %r" % (len(h), value))
	if not (np.all(np.isfinite(h)) and np.all(h > 0)):
		raise ValueError("halfLengths must be finite and positive, got %r" % (value,))
	return h


def _sphereCount(value):
	"""The number of spheres as an int >= 1; TypeError for non-integers (bool included), ValueError if < 1."""
	if isinstance(value, bool) or not isinstance(value, numbers.Integral):
		raise TypeError("nSpheres must be an integer, got %r" % (value,))
	if value < 1:
		raise ValueError("nSpheres must be >= 1, got %d" % value)
	return int(value)


def _levelPositions(nLevels, withCentre):
	"""Normalised positive positions of a symmetric layout (spacing rule), the last one 1 (touching the pole).

	With a central member: j/nLevels for j = 0..nLevels; without: (j - 1/2)/(nLevels - 1/2) for j = 1..nLevels.
	"""
	if withCentre:
		return np.arange(nLevels + 1) / nLevels
	return (np.arange(1, nLevels + 1) - 0.5) / (nLevels - 0.5)


def _chainMembers(a, c, n):
	"""Centres (n, 2) in the plane of the long axes [m] and radii (n,) [m] of a chain of n >= 2 inscribed members
	on the long axis a of a prolate spheroid (a > b = c)."""
	u = _levelPositions(n // 2, withCentre=n % 2 == 1)
	u = np.concatenate([-u[::-1], u[1:] if n % 2 == 1 else u])
	radii = c * np.sqrt(np.maximum(0.0, 1.0 - (1.0 - (c / a)**2) * u**2))
	return np.column_stack([(a * a - c * c) / a * u, np.zeros_like(u)]), radii


@functools.lru_cache(maxsize=64)
def _ringMembers(a, b, c, n):
	"""Centres (n, 2) in the plane of the long axes [m] and radii (n,) [m] of the ring layout of a flat ellipsoid
	(a >= b > c): members of the ellipsoid's local half-thickness, see the module docstring."""
	directions = _ringLayout(n, reachBothAxes=a > b)
	rho = np.linalg.norm(directions, axis=1)
	onRing = rho > 0
	unit = np.divide(directions, rho[:, None], out=np.zeros_like(directions), where=onRing[:, None])
	rim = np.full(n, a)
	rim[onRing] = 1.0 / np.sqrt((unit[onRing, 0] / a)**2 + (unit[onRing, 1] / b)**2)

	def members(scale):
		radial = np.zeros(n)
		radial[onRing] = rho[onRing] * _rimReachingPosition(rim[onRing], scale * c)
		radii = np.where(onRing, scale * c * np.sqrt(np.maximum(0.0, 1.0 - (radial / rim)**2)), c)
		return unit * radial[:, None], radii

	volume = ellipsoidVolume(np.array([a, b, c]))
	overfill = lambda scale: unionVolume(*_asCentres(*members(scale)), np.array([a, b, c]), THICKNESS_VOLUME_GRID)[0] / volume - 1.0
	scale = 1.0 if overfill(1.0) <= 0.0 else _bisect(overfill, MIN_THICKNESS_SCALE, 1.0)
	return members(scale)


def _rimReachingPosition(rim, halfThickness):
	"""Radial position s in [0, rim) [m] where a member of radius halfThickness * sqrt(1 - (s/rim)^2) centred at
	s reaches the rim: s + halfThickness sqrt(1 - (s/rim)^2) = rim (s = rim - halfThickness for a thin rim)."""
	lower, upper = np.zeros_like(rim), rim.copy()
	for _ in range(60):
		s = 0.5 * (lower + upper)
		beyond = s + halfThickness * np.sqrt(np.maximum(0.0, 1.0 - (s / rim)**2)) > rim
		lower, upper = np.where(beyond, lower, s), np.where(beyond, s, upper)
	return 0.5 * (lower + upper)


def _asCentres(inPlane, radii):
	"""3D centres (n, 3) with the in-plane coordinates on the two longest axes (x, y) and the radii, for unionVolume."""
	return np.column_stack([inPlane, np.zeros(len(radii))]), radii


def _bisect(function, lower, upper, iterations=30):
	"""Root of an increasing function on [lower, upper] with function(lower) < 0 < function(upper), by bisection."""
	for _ in range(iterations):
		middle = 0.5 * (lower + upper)
		lower, upper = (lower, middle) if function(middle) > 0.0 else (middle, upper)
	return 0.5 * (lower + upper)


def _ringLayout(n, reachBothAxes):
	"""Normalised in-plane coordinates (n, 2) of a central member (if n is odd) and concentric rings (n >= 2)."""
	counts = _ringCounts(n - n % 2, reachBothAxes)
	rho = _levelPositions(len(counts), withCentre=n % 2 == 1)
	points = [np.zeros((1, 2))] if n % 2 == 1 else []
	for ringRadius, count in zip(rho[n % 2:], counts):
		phi = 2.0 * math.pi * np.arange(count) / count
		points.append(ringRadius * np.column_stack([np.cos(phi), np.sin(phi)]))
	return np.concatenate(points)


def _ringCounts(nOnRings, reachBothAxes):
	"""Even member counts of the rings, innermost first, summing to the even number nOnRings >= 2.

	K rings with pi K (K + 1) ~ nOnRings; ring k gets a share proportional to k. With reachBothAxes (a > b) the outer
	ring's count is rounded to a multiple of 4 (when nOnRings >= 4) so that it contains the points on both long axes;
	a spheroid's ring (a = b) has no preferred direction and keeps its proportional share.
	"""
	if nOnRings < 4:
		return [nOnRings]
	nRings = max(1, round((math.sqrt(1.0 + 4.0 * nOnRings / math.pi) - 1.0) / 2.0))
	if not reachBothAxes:
		return _apportionPairs(nOnRings // 2, nRings)
	outer = min(4 * max(1, round(nOnRings / (nRings + 1) / 2.0)), 4 * (nOnRings // 4))
	innerPairs = (nOnRings - outer) // 2
	nInner = min(max(1, nRings - 1), innerPairs)
	return _apportionPairs(innerPairs, nInner) + [outer]


def _apportionPairs(nPairs, nRings):
	"""Even counts (2 * pairs, >= 2 each) of nRings inner rings, pairs in proportion to 1..nRings (largest remainder)."""
	if nRings == 0:
		return []
	weights = np.arange(1, nRings + 1, dtype=float)
	share = 1.0 + (nPairs - nRings) * weights / weights.sum()
	pairs = np.floor(share).astype(int)
	for k in np.argsort(-(share - pairs), kind='stable')[:nPairs - pairs.sum()]:
		pairs[k] += 1
	return [2 * int(p) for p in pairs]


def _rotationMatrix(quaternion):
	"""3x3 numpy rotation matrix of a minieigen Quaternion."""
	return np.array(quaternion.toRotationMatrix())


def _clumpFrameAndInertia(principalInertia, ellipsoidRotation, clumpRotation, memberOffsets, tolerance):
	"""Clump frame (local-to-global rotation matrix) and principal inertia [kg m^2] about its axes.

	Preferably the ellipsoid's frame with its axes permuted to the nearest of the clump frame YADE chose, which is
	possible when it leaves the members in place (always when YADE's frame is the ellipsoid's up to rounding, and
	for members on one line or a single member); the moments are then exactly the ellipsoid's, permuted. Otherwise
	(YADE picked a basis of a plane of equal moments, e.g. for rings in an oblate ellipsoid) YADE's frame is kept and
	the moments are the diagonal of the ellipsoid's inertia tensor in it, which must be diagonal there.

	:param principalInertia: principal moments about the ellipsoid's local axes.
	:param ellipsoidRotation, clumpRotation: local-to-global rotation matrices of the ellipsoid and of YADE's clump.
	:param memberOffsets: (N, 3) global positions of the members relative to the clump's position [m].
	:param float tolerance: largest allowed displacement of a member by the change of frame [m].
	:raise RuntimeError: if the ellipsoid's inertia tensor is not diagonal in YADE's frame.
	"""
	localAxes = ellipsoidRotation.T @ clumpRotation
	permutation = max(itertools.permutations(range(3)), key=lambda p: sum(abs(localAxes[p[i], i]) for i in range(3)))
	signedPermutation = np.zeros((3, 3))
	for i, row in enumerate(permutation):
		signedPermutation[row, i] = 1.0 if localAxes[row, i] >= 0 else -1.0
	if np.linalg.det(signedPermutation) < 0:
		signedPermutation[:, np.argmin([abs(localAxes[row, i]) for i, row in enumerate(permutation)])] *= -1.0
	aligned = ellipsoidRotation @ signedPermutation
	moved = memberOffsets @ clumpRotation @ aligned.T - memberOffsets
	if np.abs(moved).max() <= tolerance:
		return aligned, tuple(principalInertia[list(permutation)])
	tensor = localAxes.T @ np.diag(principalInertia) @ localAxes
	if np.abs(tensor - np.diag(np.diag(tensor))).max() > FRAME_TOLERANCE * principalInertia.max():
		raise RuntimeError("the clump's principal axes (from YADE's sum over member spheres) are not the ellipsoid's; choose another nSpheres")
	return clumpRotation, tuple(np.diag(tensor))


def ellipsoidVolume(h):
	"""Volume 4/3 pi abc [m^3] of the ellipsoid with half-lengths h."""
	return 4.0 / 3.0 * math.pi * np.prod(h)


def unionVolume(centres, radii, h, nGrid):
	"""Volume [m^3] of the union of spheres and the relative error of the same quadrature for the ellipsoid h.

	Lines parallel to the longest axis on an nGrid x nGrid midpoint grid: along each line the union of the
	spheres' chords is measured exactly, so the only error is the 2D midpoint rule across the lines.
	"""
	axes = np.argsort(-h, kind='stable')
	along, acrossA, acrossB = axes
	halfExtents = (np.abs(centres) + radii[:, None]).max(axis=0)

	def lineGrid(extentA, extentB):
		cellA, cellB = 2.0 * extentA / nGrid, 2.0 * extentB / nGrid
		sA = -extentA + cellA * (np.arange(nGrid) + 0.5)
		sB = -extentB + cellB * (np.arange(nGrid) + 0.5)
		gridA, gridB = np.meshgrid(sA, sB, indexing='ij')
		return gridA.ravel(), gridB.ravel(), cellA * cellB

	lineA, lineB, cellArea = lineGrid(halfExtents[acrossA], halfExtents[acrossB])
	volume = cellArea * sum(
	        _unionChordLength(centres[:, along], centres[:, acrossA], centres[:, acrossB], radii, lineA[i:i + 20000], lineB[i:i + 20000]).sum()
	        for i in range(0, len(lineA), 20000)
	)
	lineA, lineB, cellArea = lineGrid(h[acrossA], h[acrossB])
	ellipsoidChords = 2.0 * h[along] * np.sqrt(np.maximum(0.0, 1.0 - (lineA / h[acrossA])**2 - (lineB / h[acrossB])**2))
	return volume, abs(cellArea * ellipsoidChords.sum() / ellipsoidVolume(h) - 1.0)


def _unionChordLength(centreAlong, centreA, centreB, radii, lineA, lineB):
	"""Length of the union of the spheres' chords on each line (lineA, lineB) parallel to the 'along' axis [m]."""
	halfChordSquared = radii**2 - (lineA[:, None] - centreA)**2 - (lineB[:, None] - centreB)**2
	halfChord = np.sqrt(np.maximum(0.0, halfChordSquared))
	start = np.where(halfChordSquared > 0, centreAlong - halfChord, 0.0)
	end = np.where(halfChordSquared > 0, centreAlong + halfChord, 0.0)
	order = np.argsort(start, axis=1)
	start, end = np.take_along_axis(start, order, axis=1), np.take_along_axis(end, order, axis=1)
	coveredUpTo = np.maximum.accumulate(end, axis=1)
	coveredBefore = np.column_stack([np.full(len(end), -np.inf), coveredUpTo[:, :-1]])
	return np.maximum(0.0, end - np.maximum(start, coveredBefore)).sum(axis=1)
