"""Builders of super-ellipsoid bodies, in the manner of ``yade.utils.sphere``."""
import math
import random

from yade import O, utils
from yade.wrapper import Body, Material, PolySuperellipsoid, Superellipsoid
from yade.minieigenHP import Quaternion, Vector2, Vector3


def _floats(value, size, name):
	"""`size` finite floats from a sequence of numbers, else TypeError/ValueError naming `name`."""
	if isinstance(value, (str, bytes)):
		raise TypeError("%s must be a sequence of %d numbers, got the string %r" % (name, size, value))
	try:
		items = [float(x) for x in value]
	except TypeError:
		raise TypeError("%s must be a sequence of %d numbers, got %r" % (name, size, value)) from None
	except ValueError:
		raise ValueError("%s must contain numbers, got %r" % (name, value)) from None
	if len(items) != size:
		raise ValueError("%s must have %d components, got %d: %r" % (name, size, len(items), value))
	if not all(math.isfinite(x) for x in items):
		raise ValueError("%s must be finite, got %r" % (name, value))
	return items


def _vector(value, size, name):
	"""A Vector2/Vector3 of finite floats from any sequence of `size` numbers."""
	return (Vector2 if size == 2 else Vector3)(*_floats(value, size, name))


def _orientation(value):
	"""A unit Quaternion from a Quaternion or a (w, x, y, z) sequence; TypeError/ValueError otherwise."""
	if isinstance(value, Quaternion):
		w, x, y, z = value[3], value[0], value[1], value[2]  # minieigen indexes x, y, z, w
	else:
		w, x, y, z = _floats(value, 4, 'orientation (w, x, y, z)')
	if not all(math.isfinite(c) for c in (w, x, y, z)) or w * w + x * x + y * y + z * z == 0:
		raise ValueError("orientation must be a finite, non-zero quaternion, got (w, x, y, z) = (%r, %r, %r, %r)" % (w, x, y, z))
	return Quaternion(w, x, y, z).normalized()


def _material(material):
	"""The body material as ``yade.utils.sphere`` takes it: an id (-1: the last defined, or a new default FrictMat when
	there is none), a label, a Material instance, or a callable returning one; TypeError otherwise. ValueError for a
	material the contact law cannot serve: not a FrictMat, or a density that is not > 0."""
	return _served(_resolvedMaterial(material))


def _served(material):
	if type(material).__name__ != 'FrictMat':
		raise ValueError(
		        "material: the contact law (Ip2_FrictMat_FrictMat_SuperellipsoidPhys) serves FrictMat only, got a %s" % type(material).__name__
		)
	if not (math.isfinite(material.density) and material.density > 0):
		raise ValueError("material: density must be > 0 [kg/m^3] (the mass and the time step come from it), got %r" % material.density)
	return material


def _resolvedMaterial(material):
	if isinstance(material, bool):
		raise TypeError("material must be an id, a label, a Material or a callable, got %r" % (material,))
	if isinstance(material, int):
		if material < 0 and len(O.materials) == 0:
			O.materials.append(utils.defaultMaterial())
		return O.materials[material]
	if isinstance(material, str):
		return O.materials[material]
	if isinstance(material, Material):
		return material
	if callable(material):
		return material()
	raise TypeError("material must be an id, a label, a Material or a callable, got %r" % (material,))


def superellipsoidShape(halfLengths, shapeIndices=(2, 2)):
	"""A validated :yref:`Superellipsoid` shape; raises ValueError/TypeError on bad input."""
	return Superellipsoid(halfLengths=_vector(halfLengths, 3, 'halfLengths'), shapeIndices=_vector(shapeIndices, 2, 'shapeIndices'))


def superellipsoid(center, halfLengths, shapeIndices=(2, 2), orientation=Quaternion.Identity, material=-1, fixed=False, color=None, wire=False, mask=1):
	"""Create a super-ellipsoid body; mass and principal inertia are the exact values for the material's density.

	:param Vector3 center: centre position [m].
	:param Vector3 halfLengths: half-lengths (a, b, c) along the local x, y, z axes [m], each > 0.
	:param Vector2 shapeIndices: (s1, s2), 2 (ellipsoid) to 10 (near box); see :yref:`Superellipsoid`.
	:param Quaternion orientation: rotation from the local to the global frame (a Quaternion or (w, x, y, z)).
	:param material: as in ``yade.utils.sphere``: id, label, Material instance or callable (-1: the last defined, or a default FrictMat).
	:param bool fixed: block all degrees of freedom.
	:param Vector3 color: normalized RGB; random if None (the ``color`` cell field of the scenarios' VTK snapshots).
	:param bool wire: drawn as a wireframe in YADE's 3D view (Gl1_Superellipsoid).
	:param int mask: :yref:`Body.mask`.
	:return: a :yref:`Body`, to be added with ``O.bodies.append``.

	The body is :yref:`aspherical<Body.aspherical>` unless it is a sphere, so NewtonIntegrator integrates its rotation
	with the full principal inertia. For such bodies NewtonIntegrator advances :yref:`State.angMom` and derives
	:yref:`State.angVel` from it: to give a body a spin, use :func:`setAngularVelocity`.
	"""
	return _body(superellipsoidShape(halfLengths, shapeIndices), center, orientation, material, fixed, color, wire, mask)


def polySuperellipsoidShape(halfLengths, shapeIndices=(2, 2)):
	"""A validated :yref:`PolySuperellipsoid` shape from six half-lengths (+x, -x, +y, -y, +z, -z of its frame) [m];
	raises ValueError/TypeError on bad input."""
	h = _floats(halfLengths, 6, 'halfLengths (+x, -x, +y, -y, +z, -z)')
	return PolySuperellipsoid(
	        halfLengths=Vector3(h[0], h[2], h[4]), negativeHalfLengths=Vector3(h[1], h[3], h[5]), shapeIndices=_vector(shapeIndices, 2, 'shapeIndices')
	)


def sixHalfLengths(shape):
	"""The half-lengths of a :yref:`Superellipsoid` or :yref:`PolySuperellipsoid` shape along +x, -x, +y, -y, +z, -z of
	its frame [m]: what :func:`polySuperellipsoidShape` takes."""
	negative = shape.negativeHalfLengths if isinstance(shape, PolySuperellipsoid) else shape.halfLengths
	return [float(h) for pair in zip(shape.halfLengths, negative) for h in pair]


def polySuperellipsoid(center, halfLengths, shapeIndices=(2, 2), orientation=Quaternion.Identity, material=-1, fixed=False, color=None, wire=False, mask=1):
	"""Create a poly-super-ellipsoid body (Zhao & Zhao 2019): eight octant pieces sharing the shape indices, each with the
	half-lengths of its sides, e.g. an egg ``(0.01, 0.01, 0.01, 0.01, 0.012, 0.018)``. Mass and inertia are exact for
	the material's density; the body sits at its centre of mass and its axes are its principal axes.

	:param Vector3 center: position of the centre of mass [m].
	:param halfLengths: six half-lengths along +x, -x, +y, -y, +z, -z of the shape's frame [m], each > 0.
	:param Vector2 shapeIndices: (s1, s2), 2 to 10, shared by the pieces; see :yref:`Superellipsoid`.
	:param Quaternion orientation: rotation from the shape's frame to the global frame (a Quaternion or (w, x, y, z));
	    where the shape has products of inertia the body's principal frame differs from the shape's by
	    :yref:`shapeFrame<Superellipsoid.shapeFrame>`, and the body's orientation is ``orientation * shapeFrame().conjugate()``.
	:param material, fixed, color, wire, mask: as for :func:`superellipsoid`.
	:return: a :yref:`Body`, to be added with ``O.bodies.append``.
	"""
	shape = polySuperellipsoidShape(halfLengths, shapeIndices)
	return _body(shape, center, _orientation(orientation) * shape.shapeFrame().conjugate(), material, fixed, color, wire, mask)


def _body(shape, center, orientation, material, fixed, color, wire, mask):
	"""A body of a validated shape at its centre of mass `center`, its principal frame at `orientation`."""
	center = _vector(center, 3, 'center')
	orientation = _orientation(orientation)
	shape.color = _vector(color, 3, 'color') if color is not None else Vector3(random.random(), random.random(), random.random())
	shape.wire = bool(wire)
	body = Body()
	body.shape = shape
	body.mat = _material(material)
	body.state = body.mat.newAssocState()
	body.state.mass = shape.volume() * body.mat.density
	body.state.inertia = shape.principalInertia(1.0) * body.mat.density  # as yade.utils.sphere: geometric inertia times density
	body.state.pos = body.state.refPos = center
	body.state.blockedDOFs = 'xyzXYZ' if fixed else ''
	body.state.ori = body.state.refOri = orientation
	body.aspherical = not shape.isSphere()
	body.mask = mask
	return body


def setAngularVelocity(body, angVel):
	"""Set a body's angular velocity [rad/s] (global) consistently: also its angular momentum angMom = R diag(I) R^T angVel,
	which NewtonIntegrator integrates for aspherical bodies (setting only angVel would be overwritten at the next step)."""
	omega = _vector(angVel, 3, 'angVel')
	state = body.state
	local = state.ori.conjugate() * omega
	state.angVel = omega
	state.angMom = state.ori * Vector3(*(state.inertia[i] * local[i] for i in range(3)))
