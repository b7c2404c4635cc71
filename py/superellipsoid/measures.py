"""Measures of a scene of particles, the same for both models: particle frames and support, inside tests, energies
(kinetic, and the balance of YADE's energy tracker), contacts, coordination and orientational order."""
import math

import numpy as np

from yade import O, utils
from yade.wrapper import Superellipsoid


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


def centresAndMasses(ids):
	"""(centres (M, 3) [m], masses (M,) [kg]) of the particles `ids`."""
	return np.array([list(O.bodies[i].state.pos) for i in ids]).reshape(-1, 3), np.array([O.bodies[i].state.mass for i in ids])


def kineticEnergy(ids):
	"""Total kinetic energy [J] of the particles `ids` (bodies or clumps): translational plus rotational about the
	principal axes, 1/2 m v^2 + 1/2 sum L_k^2 / I_k with the angular momentum L in the body frame for aspherical bodies
	(which NewtonIntegrator integrates), 1/2 sum I_k w_k^2 for the others."""
	total = 0.0
	for i in ids:
		body = O.bodies[i]
		state = body.state
		if body.aspherical:
			rotational = 0.5 * float(np.sum(np.array(state.ori.conjugate() * state.angMom)**2 / np.array(state.inertia)))
		else:
			rotational = 0.5 * float(np.dot(np.array(state.inertia), np.array(state.ori.conjugate() * state.angVel)**2))
		total += 0.5 * state.mass * state.vel.squaredNorm() + rotational
	return total


def startEnergyTracking():
	"""Turn YADE's energy tracker on (O.trackEnergy) with its sums cleared and run one step, after which the terms that
	are states (kinetic, elastPotential) hold values; return O.energy.total() then [J], the reference of
	:func:`energyBalance`."""
	O.energy.clear()
	O.trackEnergy = True
	O.step()
	return O.energy.total()


def energyBalance(reference):
	"""YADE's energy tracker summed up (``superellipsoid.engines()`` feeds it from every contact and the integrator):
	``terms`` (O.energy's entries [J]: kinetic, elastPotential, the dissipations, gravWork and boundaryWork, minus the
	work done by gravity and by moving walls or facets), ``total`` (their sum), ``externalWork`` (|gravWork| +
	|boundaryWork|) and ``imbalance``: (total - reference) / externalWork, 0 for a run that conserves energy (None without
	external work). `reference`: O.energy.total() when tracking started (:func:`startEnergyTracking`)."""
	terms = {name: float(value) for name, value in O.energy.items()}
	total = float(O.energy.total())
	external = abs(terms.get('gravWork', 0.0)) + abs(terms.get('boundaryWork', 0.0))
	return {'terms': terms, 'total': total, 'externalWork': external, 'imbalance': (total - reference) / external if external > 0 else None}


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
