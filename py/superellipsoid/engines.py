"""One-line engine lists and time steps for scenes of super-ellipsoids, multi-sphere clumps and spheres."""
import math

from yade import O
from yade.minieigenHP import Vector3
from yade.wrapper import (
        Bo1_Box_Aabb, Bo1_Facet_Aabb, Bo1_Sphere_Aabb, Bo1_Superellipsoid_Aabb, Bo1_Wall_Aabb, ContactBookkeeper, ContactRecorder, ForceResetter,
        Ig2_Box_Sphere_SuperellipsoidGeom, Ig2_Box_Superellipsoid_SuperellipsoidGeom, Ig2_Facet_Sphere_SuperellipsoidGeom,
        Ig2_Facet_Superellipsoid_SuperellipsoidGeom, Ig2_Sphere_Sphere_SuperellipsoidGeom, Ig2_Sphere_Superellipsoid_SuperellipsoidGeom,
        Ig2_Superellipsoid_Superellipsoid_SuperellipsoidGeom, Ig2_Wall_Sphere_SuperellipsoidGeom, Ig2_Wall_Superellipsoid_SuperellipsoidGeom, InteractionLoop,
        Ip2_FrictMat_FrictMat_SuperellipsoidPhys, Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin, NewtonIntegrator, PolySuperellipsoid, Sphere,
        Superellipsoid, SuperellipsoidCollider, SuperellipsoidIntegrator
)


def engines(
        gravity=(0, 0, -9.81),
        damping=0.0,
        restitution=0.5,
        rollingFriction=0.0,
        twistingResistance=True,
        linear=False,
        normalStiffness=0.0,
        relativeTolerance=None,
        maxIterations=None,
        verletDist=None,
        hertzRadiiTolerance=None
):
	"""The full engine list for super-ellipsoids, spheres and multi-sphere clumps against walls, facets and boxes.

	:param gravity: gravitational acceleration [m/s^2].
	:param float damping: NewtonIntegrator's numerical (non-viscous) damping [-], 0 for physical runs.
	:param float restitution: coefficient of restitution e of every contact [-], in (0, 1] (the Ip2 refuses other
	    values with ValueError); sets the viscous damping of every contact, between the bodies as a whole (a clump's
	    mass for its members, several member contacts with the same body sharing one dashpot, see ContactRecorder).
	:param float rollingFriction: rolling resistance coefficient of every contact [-] (0: none, as YADE's and LIGGGHTS'
	    defaults; :yref:`Ip2_FrictMat_FrictMat_SuperellipsoidPhys.rollingFriction`). Without it a rounded (blocky)
	    particle can roll and rock on its rounded edges and corners for ever, as a sphere rolls, since a rolling point
	    contact dissipates nothing. Blocky shapes that must come to rest should take 0.2: a rounded cube (s = 4, 10 mm,
	    e = 0.5, friction 0.5) and a rod of aspect 3 dropped in four tilts on a wall then rest (Ek/(M g D) < 1e-8)
	    within 0.34 s (tests/checks/checkContactSettling.py); at 0.1 one rod still rocked on its nearly flat side at
	    1e-7 - 1e-6 after 2 s, and without it the cube still had Ek/(M g D) = 1e-3 - 4e-2.
	:param bool twistingResistance: resist relative spin about the contact normal as Coulomb friction over Hertz's
	    contact area does (Lubkin 1951; :yref:`Ip2_FrictMat_FrictMat_SuperellipsoidPhys.twistingResistance`); no new
	    parameter, the friction coefficient and the contact radius set it. Without it (YADE's and LIGGGHTS' Hertz-Mindlin)
	    a particle can spin on a corner, or on a face touched at one point, like a top: the cube above, with
	    rollingFriction 0.2, still had Ek/(M g D) = 4e-4 - 1e-2 after 2 s (docs/physics.md, Twisting resistance).
	:param bool linear: linear spring-dashpot instead of Hertz-Mindlin (needs normalStiffness [N/m]).
	:param float relativeTolerance: Newton tolerance relative to the smaller body's smallest half-length [-]; None:
	    the functors' default (:yref:`Ig2_Superellipsoid_Newton.relativeTolerance`, 1e-6).
	:param int maxIterations: Newton iteration cap; None: the functors' default (30).
	:param float hertzRadiiTolerance: how far (relative to the smallest half-length) a contact may move on both surfaces
	    before its Hertz radii are recomputed; 0 recomputes them every step; None: the functors' default
	    (:yref:`Ig2_Superellipsoid_Base.hertzRadiiTolerance`, 1e-4).
	:param float verletDist: the collider's verlet distance [m]; negative: relative to the smallest half-length or sphere
	    radius; 0 runs the collider every step. None (default): 0.03 of the smallest size in scenes with super-ellipsoids,
	    0.1 in scenes of spheres and clumps only (YADE's own is 0.5); the former is applied at the collider's first run
	    that sees super-ellipsoids (:yref:`SuperellipsoidCollider.superellipsoidVerletDist`). Smaller margins leave
	    fewer potential pairs for the interaction loop to visit each step while the collider runs more often: with the
	    rotation margin of 0.02 rad the super-ellipsoids' flowing bed keeps half as many and runs 0.8x as long, with the
	    collider at about 1 % of the step; spheres gain nothing below 0.1 and clumps lose (docs/performance.md).
	:return: [ForceResetter, SuperellipsoidCollider, InteractionLoop, ContactBookkeeper, SuperellipsoidIntegrator]
	    (YADE's NewtonIntegrator with a symplectic rotation of aspherical bodies and their right kinetic energy in
	    ``O.energy``, which every contact feeds when ``O.trackEnergy`` is set); the collider
	    is labelled ``collider`` (as in YADE's default engines, and as yade.mpy expects: see :func:`prepareForMpy`), the
	    loop ``superellipsoidLoop`` and its first functor (super-ellipsoid pairs) ``superellipsoidIg2``. The loop's
	    callback :yref:`ContactRecorder` tells each contact what it needs from the others (clump members' contacts
	    that share a dashpot, facet contacts handed over); ContactBookkeeper reports the functors' errors and keeps the
	    loop balanced across threads. A hand-made engine list needs both for the same physics.

	Every contact, super-ellipsoids and spheres (free or clump members) alike, is a SuperellipsoidGeom handled by one Ip2
	and one law, so that the super-ellipsoid and multi-sphere models get exactly the same contact physics.

	The collider is a :yref:`SuperellipsoidCollider`: YADE's InsertionSortCollider reruns only when bodies translate,
	while a rotating elongated particle changes its box in place; this one also reruns after rotations.
	"""
	physics = Ip2_FrictMat_FrictMat_SuperellipsoidPhys(
	        restitution=float(restitution),
	        rollingFriction=rollingFriction,
	        twistingResistance=bool(twistingResistance),
	        linear=linear,
	        normalStiffness=normalStiffness
	)
	if not (math.isfinite(float(damping)) and 0 <= float(damping) < 1):
		raise ValueError("damping must be in [0, 1), got %r" % (damping,))
	radiiSettings = {} if hertzRadiiTolerance is None else {'hertzRadiiTolerance': hertzRadiiTolerance}
	ig2Settings = dict(
	        radiiSettings,
	        **{name: value for name, value in (('relativeTolerance', relativeTolerance), ('maxIterations', maxIterations)) if value is not None}
	)
	return [
	        ForceResetter(),
	        SuperellipsoidCollider(
	                [Bo1_Superellipsoid_Aabb(), Bo1_Sphere_Aabb(),
	                 Bo1_Facet_Aabb(), Bo1_Wall_Aabb(), Bo1_Box_Aabb()],
	                verletDist=-0.1 if verletDist is None else verletDist,
	                superellipsoidVerletDist=-0.03 if verletDist is None else 0,
	                label='collider'
	        ),
	        InteractionLoop(
	                [
	                        Ig2_Superellipsoid_Superellipsoid_SuperellipsoidGeom(label='superellipsoidIg2', **ig2Settings),
	                        Ig2_Sphere_Superellipsoid_SuperellipsoidGeom(**ig2Settings),
	                        Ig2_Wall_Superellipsoid_SuperellipsoidGeom(**radiiSettings),
	                        Ig2_Facet_Superellipsoid_SuperellipsoidGeom(**radiiSettings),
	                        Ig2_Box_Superellipsoid_SuperellipsoidGeom(**radiiSettings),
	                        Ig2_Sphere_Sphere_SuperellipsoidGeom(),
	                        Ig2_Wall_Sphere_SuperellipsoidGeom(**radiiSettings),
	                        Ig2_Facet_Sphere_SuperellipsoidGeom(**radiiSettings),
	                        Ig2_Box_Sphere_SuperellipsoidGeom(**radiiSettings),
	                ], [physics], [Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin()],
	                callbacks=[ContactRecorder()],
	                label='superellipsoidLoop'
	        ),
	        ContactBookkeeper(),
	        SuperellipsoidIntegrator(gravity=gravity, damping=damping),
	]


def hertzContactTime(mass, radius, effectiveYoung, velocity, flatWidths=None):
	"""Duration [s] of an undamped Hertzian impact: reduced mass [kg], Hertz radius R* [m], E* [Pa], normal impact
	velocity [m/s]. With `flatWidths` (w1, w2) [m] the contact is between flat faces of those half-widths, where the
	contact law bounds R* by w1 w2 / overlap (see Ig2_Superellipsoid_Base) and the force becomes linear in the overlap,
	F = 4/3 E* sqrt(w1 w2) overlap: then the duration is that of the spring, pi sqrt(m / k)."""
	if flatWidths is not None:
		return linearContactTime(mass, 4.0 / 3.0 * effectiveYoung * math.sqrt(flatWidths[0] * flatWidths[1]))
	return 2.868 * (mass * mass / (radius * effectiveYoung * effectiveYoung * velocity))**0.2


def linearContactTime(mass, stiffness):
	"""Duration [s] of an undamped linear-spring impact, pi sqrt(m / k), for a reduced mass [kg] and stiffness [N/m]."""
	return math.pi * math.sqrt(mass / stiffness)


def _flatSurface(shape):
	"""(Hertz radius R [m] of the flattest curved part, flat-face half-widths or None) of a super-ellipsoid or sphere; of
	a poly-super-ellipsoid the flattest of its octant pieces'."""
	if isinstance(shape, Sphere):
		return shape.radius, None
	pieces = [sorted(h, reverse=True) for h in _octantHalfLengths(shape)]
	if max(shape.shapeIndices) > 2:
		return None, max(((a, b) for a, b, _ in pieces), key=lambda w: w[0] * w[1])  # zero curvature at the face's centre
	return max(a * b / c for a, b, c in pieces), None  # ellipsoid: principal radii a^2/c and b^2/c at the pole of c


def _octantHalfLengths(shape):
	"""The half-lengths of each octant piece of a super-ellipsoid (one) or poly-super-ellipsoid (eight)."""
	if not isinstance(shape, PolySuperellipsoid):
		return [tuple(shape.halfLengths)]
	sides = list(zip(shape.halfLengths, shape.negativeHalfLengths))
	return [(x, y, z) for x in sides[0] for y in sides[1] for z in sides[2]]


def _membersOnAPlane(clump, peakOverlap):
	"""Largest number of a clump's members that touch a plane together, over planes normal to the clump's principal
	axes: those whose lowest point is within `peakOverlap` [m] of the clump's."""
	members = [O.bodies[i] for i in clump.shape.members.keys()]
	most = 1
	for k in range(3):
		axis = clump.state.ori * Vector3.Unit(k)
		for sense in (1, -1):
			lowest = [sense * (m.state.pos - clump.state.pos).dot(axis) - m.shape.radius for m in members]
			most = max(most, sum(1 for h in lowest if h - min(lowest) < peakOverlap))
	return most


def _contactDuration(carrier, surfaces, velocity, law):
	"""Duration [s] of the stiffest contact a dynamic body makes: a head-on impact at `velocity` with an identical body,
	through the stiffest of its `surfaces` (super-ellipsoid or sphere bodies: itself, or a clump's members); the members
	of a clump that touch a plane together act in parallel (n springs: k -> n k; n Hertz contacts: E* -> n E*)."""
	mass = 0.5 * carrier.state.mass
	if law is not None and law.linear:
		duration = linearContactTime(mass, law.normalStiffness)
		exponent = -0.5
	else:
		durations = []
		for s in surfaces:
			radius, flatWidths = _flatSurface(s.shape)
			durations.append(
			        hertzContactTime(mass, 0.5 * radius if radius else None, s.mat.young / (2 * (1 - s.mat.poisson**2)), velocity, flatWidths)
			)
		duration = min(durations)
		exponent = -0.4
	parallel = _membersOnAPlane(carrier, 3 * 0.34 * velocity * duration) if carrier.isClump else 1  # within 3 peak overlaps (0.34 v t_c)
	return duration * parallel**exponent


def _contactLaw():
	"""The Ip2_FrictMat_FrictMat_SuperellipsoidPhys of O.engines' interaction loop, or None."""
	for engine in O.engines:
		for functor in getattr(getattr(engine, 'physDispatcher', None), 'functors', []):
			if isinstance(functor, Ip2_FrictMat_FrictMat_SuperellipsoidPhys):
				return functor
	return None


def _fallVelocity(bodies):
	"""A stated estimate of the fastest impact [m/s]: the largest of 1 m/s, the fastest body's speed and the speed of a
	fall through the scene's height along the gravity of O.engines' NewtonIntegrator."""
	gravity = next((e.gravity for e in O.engines if isinstance(e, NewtonIntegrator)), None)
	fastest = max([b.state.vel.norm() for b in bodies if b.dynamic] + [1.0])
	if gravity is None or gravity.norm() == 0:
		return fastest
	down = gravity.normalized()
	heights = [b.state.pos.dot(down) for b in list(O.bodies) + list(bodies) if b]  # templates not in the scene too
	return max(fastest, math.sqrt(2 * gravity.norm() * (max(heights) - min(heights))))


def criticalTimeStep(fraction=0.02, impactVelocity=None, bodies=None):
	"""A time step [s] for O.dt from the contact physics: `fraction` of the shortest contact duration in the scene.

	Rule: for each dynamic super-ellipsoid, sphere and clump of `bodies` (default O.bodies), the stiffest contact it can
	make is a head-on impact at `impactVelocity` with an identical body (reduced mass m/2, E* = E / (2 (1 - nu^2))):
	Hertz with R* = R/2, R the Hertz radius of its flattest curved part (sphere or clump member: its radius; ellipsoid
	a >= b >= c: ab/c, ellipticity ignored, which changes the duration by < 2 %); a flat face (shape index > 2) makes a
	contact linear in the overlap, F = 4/3 E* sqrt(a b) overlap (the law's bound of the contact width by the body's);
	with the linear law (``engines(linear=True)``) the spring ``normalStiffness``. A clump's mass is the whole clump's,
	with the radius of its largest member, and its members that touch a plane together (within 3 peak overlaps of one
	contact) act in parallel: n Hertz contacts shorten the duration by n^(-2/5), n springs by n^(-1/2). The duration is
	that of the undamped impact (Hertz: 2.868 (m*^2 / (R* E*^2 v))^(1/5); spring: pi sqrt(m*/k)); damping lengthens it.

	:param float fraction: fraction of the contact duration [-], in (0, 0.5]; the default 0.02 gives rebounds within
	    1 % of those at a 20 times smaller step for super-ellipsoids, spheres and clumps of 3 to 17 spheres (docs/physics.md,
	    time-step table; 0.03 missed it for 17-sphere clumps lying flat). Larger fractions (up to ~0.1) stay stable and
	    suit settling runs where the rebound does not matter.
	:param float impactVelocity: the fastest normal impact expected [m/s]; None: the largest of 1 m/s, the fastest
	    body's speed and the speed of a fall through the scene's height (along gravity).
	:param bodies: the bodies to take instead of O.bodies; they need not be in the scene: template bodies
	    (``superellipsoid(...)``, ``utils.sphere(...)`` not appended) give the time step of a scene still to be filled,
	    e.g. by ``superellipsoid.pack.factory``.
	:raises ValueError: when there is no dynamic super-ellipsoid or sphere, a body without mass, or for a bad fraction
	    or velocity.
	"""
	if not (math.isfinite(fraction) and 0 < fraction <= 0.5):
		raise ValueError("fraction must be in (0, 0.5], got %r" % (fraction,))
	carriers = {}  # carrier body -> its surfaces: a clump's members share their clump; a body not in the scene (a
	# template for a scene to be filled, id -1) carries itself
	for b in (O.bodies if bodies is None else bodies):
		if b and isinstance(b.shape, (Sphere, Superellipsoid)) and (b.dynamic or b.isClumpMember):
			member = b.isClumpMember and b.clumpId >= 0
			key = b.clumpId if member else b.id if b.id >= 0 else ('template', id(b))
			carriers.setdefault(key, (O.bodies[b.clumpId] if member else b, []))[1].append(b)
	if not carriers:
		raise ValueError("criticalTimeStep: no dynamic super-ellipsoid or sphere in the scene (or in bodies)")
	for carrier, _ in carriers.values():
		if not (math.isfinite(carrier.state.mass) and carrier.state.mass > 0):
			raise ValueError("criticalTimeStep: body %d has mass %r: its material's density must be > 0" % (carrier.id, carrier.state.mass))
	velocity = _fallVelocity([carrier for carrier, _ in carriers.values()]) if impactVelocity is None else float(impactVelocity)
	if not (math.isfinite(velocity) and velocity > 0):
		raise ValueError("impactVelocity must be > 0 [m/s], got %r" % (impactVelocity,))
	law = _contactLaw()
	durations = [_contactDuration(carrier, surfaces, velocity, law) for carrier, surfaces in carriers.values()]
	return fraction * min(durations)
