"""ParaView output and text export of scenes of super-ellipsoids, spheres and clumps.

YADE's ``VTKRecorder`` and ``export.VTKExporter`` skip super-ellipsoids, and ``export.textExt`` drops them and writes
clump members as free spheres; this module writes them all::

	from superellipsoid import engines, superellipsoid, criticalTimeStep, export
	O.bodies.append(superellipsoid((0, 0, 0.05), (0.02, 0.01, 0.01)))
	O.engines = engines(gravity=(0, 0, -9.81)) + [export.VtkRecorder('out', iterPeriod=1000)]
	O.dt = criticalTimeStep()
	O.run(5000, True)  # out/particles.pvd, out/contacts.pvd: steps 0, 1000, ..., 4000, for ParaView
	export.vtk('out/final')  # one snapshot: out/final_particles.vtu, out/final_contacts.vtp
	export.textExport('bed.txt')  # shapes and poses, one line per particle; textImport('bed.txt') rebuilds them

*Particles* are the super-ellipsoids, the spheres and the clumps of ``O.bodies`` (a clump member stands for its clump);
walls, facets, boxes and bodies of other shapes are not particles here.

VTK files
---------
VTK XML, binary and compressed: ``header_type="UInt64"``, ``compressor="vtkZLibDataCompressor"``, the arrays in an
appended raw block, each in zlib blocks of 64 KiB. ParaView, VisIt and VTK's readers open them; numpy and zlib write
them (the VTK Python module is not needed).

* ``mode='surface'``, ``particles*.vtu`` (unstructured grid): every super-ellipsoid as the closed mesh of
  :meth:`Superellipsoid.surfaceMesh`, a sphere and each member of a clump as the mesh of a sphere. That mesh is a
  lattice whose cells the method gives as two triangles (a, b, c), (a, c, d); they are written as the quad
  (a, b, c, d) (VTK_QUAD; half the cells and cell data of triangles), so every edge is shared by two quads, no point is
  repeated and the quads are wound outwards. Points [m] in single precision (``doublePoints=True``: double, the
  files about 1.6 times larger). Cell data, the particle's values on each of its cells: ``particle`` (body id; a
  clump's id on its members' cells), ``kind`` (0 super-ellipsoid, 1 sphere, 2 clump), ``color``, ``halfLengths`` [m],
  ``shapeIndices`` (s1, s2), ``velocity`` [m/s], ``angularVelocity`` [rad/s], ``axis`` (the local x axis in global
  coordinates), all in double precision.
* ``mode='glyph'``, ``glyphs*.vtp`` (polydata of vertices): one point per particle at its centre [m]; point data
  ``particle``, ``kind``, ``color``, ``halfLengths`` [m], ``shapeIndices``, ``velocity`` [m/s], ``angularVelocity``
  [rad/s], ``orientation`` (unit quaternion w, x, y, z, local to global), ``axisX``, ``axisY``, ``axisZ`` (the
  rotation matrix's columns: the local axes in global coordinates) and ``shapeTensor`` (9 components, the columns
  a axisX, b axisY, c axisZ in VTK's order). In ParaView: filter Tensor Glyph, tensors ``shapeTensor``, Extract
  Eigenvalues off, glyph type Sphere (radius 0.5) and scale factor 2 draws each particle as its ellipsoid (a
  Superquadric glyph has one roundness for all); the other arrays serve a Python Calculator or the Glyph filter.
* contacts, ``contacts*.vtp`` (polydata of lines): one line per contact with a non-zero normal force that involves a
  particle written, from the centre of body 1 to that of body 2 (clump members as their clump; the contact point
  instead of the centre of a wall, facet, box or particle not written); cell data ``particle1``, ``particle2`` (body
  ids, clump members as their clump), ``normalForceMagnitude`` [N], ``contactPoint`` [m], ``normal`` (unit, from body
  1 to body 2), ``normalForce`` and ``shearForce`` [N] (on body 2, as the interaction holds them).

A sphere's ``halfLengths`` and ``shapeIndices`` are (r, r, r) and (2, 2); a clump's describe the solid ellipsoid of
the clump's mass and principal inertia about its own axes (for a :func:`multisphere` clump the ellipsoid it
approximates, half-lengths in the clump's axis order), shape indices (2, 2).

Mesh resolution: `subdivisions` is :meth:`Superellipsoid.surfaceMesh`'s count of lattice cells along the shortest
half-length, 1 to 64; its volume error falls as about 1/subdivisions^2. The default DEFAULT_SUBDIVISIONS = 5 makes a
sphere of 150 quads (152 points) and an ellipsoid of aspect 2 of 250 quads; the volume enclosed is below the exact
one by 2.3 to 3.2 % for ellipsoids and blocky shapes and by 4.2 % for spheres and clump members (subdivisions 6: 1.7
to 2.2 % and 3.0 %; 8: 1.0 to 1.3 % and 1.7 %; 12, the scenario scripts' setting: 0.4 to 0.6 % and 0.75 %).

Cost of a snapshot, measured with :func:`snapshotCost` (a cubic lattice of super-ellipsoids, half ellipsoids of
aspect 2, half blocky shapes, in random orientations and in touch): run a script holding
``from superellipsoid import export; print(export.snapshotCost(10000))`` with ``yade -n -x``. On a 2-core machine,
10 000 particles took 4.5 kB per particle (45 MB) and about 3 s with the default settings, 0.43 kB per particle and
0.5 s in glyph mode (SNAPSHOT_COST has the figures).

Text files
----------
:func:`textExport` writes one particle per line, the numbers as Python's repr, which reads back to the same doubles::

	se x y z qw qx qy qz a b c s1 s2
	pse x y z qw qx qy qz a+ a- b+ b- c+ c- s1 s2
	sphere x y z qw qx qy qz r
	clump x y z qw qx qy qz volume Ix Iy Iz n x1 y1 z1 r1 ... xn yn zn rn

centre [m], orientation (unit quaternion, local to global), half-lengths [m], shape indices, radius [m]; ``pse``, a
:yref:`PolySuperellipsoid`, has the six half-lengths of its shape's frame along +x, -x, +y, -y, +z, -z, its centre of
mass and the orientation of its body (principal) frame. A clump's
``volume`` = mass / density [m^3] and geometric principal inertia I / density [m^5] (about its local axes) keep its
mass and inertia with the density of whatever material it is imported with (a :func:`multisphere` clump carries the
ellipsoid's, not the sum of its spheres'); its ``n`` member spheres are given by their centres in the clump's local
frame [m] (as the clump holds them) and their radii [m]. A clump is written by its members, not by the arguments of
the function that built it: a clump does not record them (it may come from :func:`multisphere`, from ``pack.cloud``
or from ``O.bodies.appendClumped`` of one's own spheres), the members are what touches other bodies, and a file of
members reads back to the same bodies even if :func:`multisphere`'s construction changes. :func:`textImport` rebuilds
the bodies with a material; lines starting with ``#`` are comments.
"""
import json
import math
import os
import time
import zlib

import numpy as np

from yade import O
from yade.minieigenHP import Quaternion, Vector3
from yade.wrapper import PolySuperellipsoid, PyRunner, Sphere, Superellipsoid

from .bodies import sixHalfLengths

DEFAULT_SUBDIVISIONS = 5
"""Default mesh cells along a particle's shortest half-length (enclosed volume 2.3 to 4.2 % below the exact one, see
the module docstring)."""

SNAPSHOT_COST = """Size and time of a snapshot (particles and contacts files) measured by ``snapshotCost`` under ``yade -n``
on a 2-core machine (2026-12), 10 000 particles with 17 524 contacts: default settings (surface, subdivisions 5,
single-precision points) 45 MB (4.5 kB per particle: 43.4 MB of surfaces, 1.75 MB of contacts, 100 B per contact) in
3.0 to 3.3 s; with doublePoints 7.4 kB per particle, 3.9 s; subdivisions 8: 10.9 kB, 7.3 s; glyph mode 0.43 kB per
particle (0.26 kB of glyphs), 0.5 s. The scenario scripts' setting (12 subdivisions, double points): 23.6 kB per
particle, 1.2 s for 1 000 (the legacy ASCII files of before took 880 kB and 50 ms per particle). Size and time grow in
proportion to the particles, the time mostly zlib's; other machines differ: measure there."""
"""The figures of :func:`snapshotCost` on the machine where they were measured."""

MODES = ('surface', 'glyph')
"""How particles are written: closed surface meshes (.vtu) or one point per particle (.vtp)."""

WHAT = ('particles', 'contacts')
"""What a snapshot can hold."""

ZLIB_LEVEL = 1
"""zlib compression level of the VTK data blocks (1, the fastest: higher levels made the files hardly smaller)."""

BLOCK_SIZE = 1 << 16
"""Uncompressed size of a compressed VTK data block [bytes]."""

TAG_PREFIX = 'superellipsoid.export.vtk.'
"""Prefix of the ``O.tags`` key where a :func:`VtkRecorder` keeps its series (saved with the scene)."""

KIND_SUPERELLIPSOID, KIND_SPHERE, KIND_CLUMP = 0, 1, 2
"""Values of the ``kind`` field."""

_MESH_CACHE = {}
"""Local surface meshes by (halfLengths, shapeIndices, subdivisions): (points n x 3, cells m x 4)."""

_MESH_CACHE_SIZE = 4096
"""Most meshes kept in _MESH_CACHE (a scene of more shapes builds them again)."""

# ---------------------------------------------------------------------------------------------------------------------
# Arguments


def _checkedWhat(what):
	if isinstance(what, str):
		what = (what,)
	try:
		what = tuple(what)
	except TypeError:
		raise TypeError("what must be %s or a sequence of them, got %r" % (' or '.join(map(repr, WHAT)), what)) from None
	if not what or len(set(what)) != len(what) or any(w not in WHAT for w in what):
		raise ValueError("what must list %s or both, each once, got %r" % (' or '.join(map(repr, WHAT)), what))
	return tuple(w for w in WHAT if w in what)


def _checkedMode(mode):
	if mode not in MODES:
		raise ValueError("mode must be one of %s, got %r" % (', '.join(map(repr, MODES)), mode))
	return mode


def _checkedInteger(value, name, lowest, highest=None, meaning=''):
	if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < lowest or (highest is not None and value > highest):
		limits = 'from %d to %d' % (lowest, highest) if highest is not None else '>= %d' % lowest
		raise ValueError("%s must be an integer %s%s, got %r" % (name, limits, meaning, value))
	return int(value)


def _checkedSubdivisions(subdivisions):
	return _checkedInteger(subdivisions, 'subdivisions', 1, 64, ' (mesh cells along the shortest half-length)')


def _checkedIds(ids):
	"""None (all particles) or a list of ids of bodies that are super-ellipsoids, spheres, clumps or clump members."""
	if ids is None:
		return None
	try:
		ids = [int(i) for i in ids]
	except (TypeError, ValueError):
		raise TypeError("ids must be None or a sequence of body ids, got %r" % (ids,)) from None
	for i in ids:
		body = O.bodies[i] if 0 <= i < len(O.bodies) else None
		if body is None:
			raise ValueError("ids: there is no body %d in O.bodies" % i)
		if not _isParticle(body) and not body.isClumpMember:
			raise ValueError("ids: body %d is a %s, not a super-ellipsoid, sphere or clump" % (i, type(body.shape).__name__))
	return ids


def _checkedPath(path, name):
	if isinstance(path, os.PathLike):
		path = os.fspath(path)
	if not isinstance(path, str) or not path:
		raise TypeError("%s must be a non-empty path, got %r" % (name, path))
	return path


def _makeFolder(folder, name, value):
	"""Create a folder; ValueError naming the argument when it cannot be."""
	try:
		os.makedirs(folder, exist_ok=True)
	except OSError as error:
		raise ValueError("%s=%r: cannot create the folder %s (%s)" % (name, value, folder, error.strerror or error)) from None


# ---------------------------------------------------------------------------------------------------------------------
# The particles as arrays


def _isParticle(body):
	return body is not None and not body.isClumpMember and (body.isClump or isinstance(body.shape, (Superellipsoid, Sphere)))


def _particleBodies(ids):
	"""The particle bodies: those of `ids` (a clump member as its clump, each once), or all of O.bodies'."""
	if ids is None:
		return [b for b in O.bodies if _isParticle(b)]
	seen, bodies = set(), []
	for i in ids:
		body = O.bodies[i]
		if body.isClumpMember:
			body = O.bodies[body.clumpId]
		if body.id not in seen:
			seen.add(body.id)
			bodies.append(body)
	return bodies


def _vec(v):
	return (v[0], v[1], v[2])


class _Particles:
	"""Per-particle arrays of `bodies`: ids, kind, pos [m], quat (w, x, y, z), vel, angVel, color, halfLengths,
	shapeIndices (see the module docstring for spheres and clumps); members[k]: the spheres [(centre, radius)] of a
	sphere or clump, [] for a super-ellipsoid."""

	def __init__(self, bodies):
		n = len(bodies)
		self.ids = np.empty(n, np.int32)
		self.kind = np.empty(n, np.uint8)
		self.pos, self.vel, self.angVel, self.color, self.halfLengths = (np.empty((n, 3)) for _ in range(5))
		self.quat, self.shapeIndices = np.empty((n, 4)), np.empty((n, 2))
		self.negativeHalfLengths = np.zeros((n, 3))  # a poly-super-ellipsoid's along -x, -y, -z (0: an ordinary shape)
		self.members = []
		for k, body in enumerate(bodies):
			state, shape = body.state, body.shape
			q = state.ori
			self.ids[k] = body.id
			self.pos[k], self.quat[k] = _vec(state.pos), (q[3], q[0], q[1], q[2])
			self.vel[k], self.angVel[k] = _vec(state.vel), _vec(state.angVel)
			if isinstance(shape, Superellipsoid):
				self.kind[k] = KIND_SUPERELLIPSOID
				self.halfLengths[k], self.shapeIndices[k] = _vec(shape.halfLengths), (shape.shapeIndices[0], shape.shapeIndices[1])
				if isinstance(shape, PolySuperellipsoid):
					self.negativeHalfLengths[k] = _vec(shape.negativeHalfLengths)
				self.color[k] = _vec(shape.color)
				self.members.append([])
			elif body.isClump:
				self.kind[k] = KIND_CLUMP
				members = [O.bodies[m] for m in shape.members.keys()]
				self.color[k] = _vec(members[0].shape.color)
				self.halfLengths[k], self.shapeIndices[k] = _inertiaEllipsoid(state.mass, state.inertia), (2, 2)
				self.members.append([(_vec(m.state.pos), _memberRadius(m, body)) for m in members])
			else:
				self.kind[k] = KIND_SPHERE
				r = shape.radius
				self.halfLengths[k], self.shapeIndices[k] = (r, r, r), (2, 2)
				self.color[k] = _vec(shape.color)
				self.members.append([(_vec(state.pos), r)])
		if n:
			self.quat /= np.linalg.norm(self.quat, axis=1)[:, None]

	def rotations(self):
		"""Rotation matrices (n x 3 x 3, local to global) of the orientations."""
		return rotationMatrices(self.quat)

	def fields(self):
		"""The per-particle fields both modes write: name -> array of n rows."""
		return {
		        'particle': self.ids,
		        'kind': self.kind,
		        'color': self.color,
		        'halfLengths': self.halfLengths,
		        'shapeIndices': self.shapeIndices,
		        'velocity': self.vel,
		        'angularVelocity': self.angVel,
		}


def _memberRadius(member, clump):
	if not isinstance(member.shape, Sphere):
		raise ValueError(
		        "clump %d has a member %d of shape %s: only clumps of spheres are written" % (clump.id, member.id, type(member.shape).__name__)
		)
	return member.shape.radius


def _inertiaEllipsoid(mass, inertia):
	"""Half-lengths [m] of the solid ellipsoid of this mass [kg] and principal inertia [kg m^2] (I_x = m (b^2 + c^2) / 5)."""
	if not mass > 0:
		return (0.0, 0.0, 0.0)
	moments = np.array(_vec(inertia))
	return tuple(np.sqrt(np.maximum(2.5 / mass * (moments.sum() - 2 * moments), 0.0)))


def rotationMatrices(quaternions):
	"""Rotation matrices (n x 3 x 3) of unit quaternions, an n x 4 array of (w, x, y, z)."""
	w, x, y, z = np.asarray(quaternions, float).reshape(-1, 4).T
	return np.stack(
	        [
	                np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
	                np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
	                np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
	        ], -2
	)


def localMesh(halfLengths, shapeIndices, subdivisions=DEFAULT_SUBDIVISIONS, negativeHalfLengths=None):
	"""The surface mesh written for a super-ellipsoid, in its local (body) frame: (points [m], an n x 3 array; cells, an
	m x 4 int array of quads, or m x 3 of triangles). From :meth:`Superellipsoid.surfaceMesh`, whose triangles come in
	pairs (a, b, c), (a, c, d), the halves of a lattice cell: each pair becomes the quad (a, b, c, d) (the triangles are
	kept should the pairs not be there). With `negativeHalfLengths` (along -x, -y, -z, not all 0) a
	:yref:`PolySuperellipsoid`'s. Kept in a cache."""
	negative = (0.0, 0.0, 0.0) if negativeHalfLengths is None else tuple(map(float, negativeHalfLengths))
	key = tuple(map(float, halfLengths)) + tuple(map(float, shapeIndices)) + (int(subdivisions),) + negative
	mesh = _MESH_CACHE.get(key)
	if mesh is None:
		if len(_MESH_CACHE) >= _MESH_CACHE_SIZE:
			_MESH_CACHE.clear()
		poly = any(negative)
		shape = PolySuperellipsoid(halfLengths=key[:3], negativeHalfLengths=negative,
		                           shapeIndices=key[3:5]) if poly else Superellipsoid(halfLengths=key[:3], shapeIndices=key[3:5])
		vertices, triangles = shape.surfaceMesh(key[5])
		cells = np.array(triangles, np.int64)
		first, second = cells[0::2], cells[1::2]
		if len(cells) % 2 == 0 and np.array_equal(first[:, 0], second[:, 0]) and np.array_equal(first[:, 2], second[:, 1]):
			cells = np.column_stack([first, second[:, 2]])
		mesh = _MESH_CACHE[key] = (np.array([_vec(v) for v in vertices]), cells)
	return mesh


def _surfaceArrays(particles, subdivisions):
	"""(points, connectivity, points per cell, cells per particle) of the closed meshes of the particles, in their
	order; super-ellipsoids of one shape are placed together."""
	n = len(particles.ids)
	if not n:
		return np.zeros((0, 3)), np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0, np.int64)
	pieces = [None] * n  # (points, local cells) per particle
	rotations = particles.rotations()
	groups = {}
	for k in np.flatnonzero(particles.kind == KIND_SUPERELLIPSOID):
		groups.setdefault(tuple(particles.halfLengths[k]) + tuple(particles.shapeIndices[k]) + tuple(particles.negativeHalfLengths[k]), []).append(k)
	for key, members in groups.items():
		local, cells = localMesh(key[:3], key[3:5], subdivisions, key[5:])
		members = np.array(members)
		points = particles.pos[members, None, :] + np.einsum('gij,vj->gvi', rotations[members], local)
		for k, p in zip(members, points):
			pieces[k] = (p, cells)
	sphere, sphereCells = localMesh((1.0, 1.0, 1.0), (2.0, 2.0), subdivisions)
	for k in np.flatnonzero(particles.kind != KIND_SUPERELLIPSOID):
		centres = np.array([c for c, _ in particles.members[k]])
		radii = np.array([r for _, r in particles.members[k]])
		points = (centres[:, None, :] + radii[:, None, None] * sphere[None]).reshape(-1, 3)
		cells = (sphereCells[None] + len(sphere) * np.arange(len(radii))[:, None, None]).reshape(-1, sphereCells.shape[1])
		pieces[k] = (points, cells)
	counts = np.array([len(p) for p, _ in pieces], np.int64)
	offsets = np.concatenate([[0], np.cumsum(counts)[:-1]])
	connectivity = np.concatenate([(c + o).ravel() for (_, c), o in zip(pieces, offsets)])
	cellsPerParticle = np.array([len(c) for _, c in pieces], np.int64)
	sizes = np.repeat([c.shape[1] for _, c in pieces], cellsPerParticle)
	return np.concatenate([p for p, _ in pieces]), connectivity, sizes, cellsPerParticle


def _contactArrays(wanted):
	"""The contact network of the particles `wanted` (a set of ids): (end points, 2 per contact; fields)."""
	rows = []
	bodies = O.bodies
	for interaction in O.interactions:
		if not interaction.isReal:
			continue
		phys = interaction.phys
		force = getattr(phys, 'normalForce', None)
		if force is None or force.norm() == 0:
			continue
		first, second = bodies[interaction.id1], bodies[interaction.id2]
		if first.isClumpMember:
			first = bodies[first.clumpId]
		if second.isClumpMember:
			second = bodies[second.clumpId]
		if first.id not in wanted and second.id not in wanted:
			continue
		point = _vec(interaction.geom.contactPoint)
		rows.append(
		        (
		                _vec(first.state.pos) if first.id in wanted else point, _vec(second.state.pos) if second.id in wanted else point, first.id,
		                second.id, point, _vec(interaction.geom.normal), _vec(force), _vec(getattr(phys, 'shearForce', (0.0, 0.0, 0.0)))
		        )
		)
	n = len(rows)
	vectors = lambda c: np.array([r[c] for r in rows], float).reshape(n, 3)
	normalForce = vectors(6)
	fields = {
	        'particle1': np.array([r[2] for r in rows], np.int32),
	        'particle2': np.array([r[3] for r in rows], np.int32),
	        'normalForceMagnitude': np.linalg.norm(normalForce, axis=1),
	        'contactPoint': vectors(4),
	        'normal': vectors(5),
	        'normalForce': normalForce,
	        'shearForce': vectors(7),
	}
	return np.stack([vectors(0), vectors(1)], 1).reshape(-1, 3), fields


# ---------------------------------------------------------------------------------------------------------------------
# VTK XML

_VTK_TYPES = {
        np.dtype(np.float64): 'Float64',
        np.dtype(np.float32): 'Float32',
        np.dtype(np.int64): 'Int64',
        np.dtype(np.int32): 'Int32',
        np.dtype(np.uint8): 'UInt8',
}


def _compressed(array, entropyOnly=False):
	"""An array in the zlib block layout of VTK's XML format (header_type UInt64): a header of UInt64 (number of
	blocks, uncompressed block size, uncompressed size of the last block if it is partial, else 0, compressed size of
	each block) followed by the blocks, each a zlib stream. `entropyOnly`: Huffman coding without string matching
	(zlib's Z_HUFFMAN_ONLY), as small for point coordinates and three times as fast."""
	raw = np.ascontiguousarray(array, array.dtype.newbyteorder('<')).tobytes()
	strategy = zlib.Z_HUFFMAN_ONLY if entropyOnly else zlib.Z_DEFAULT_STRATEGY
	blocks = []
	for at in range(0, len(raw), BLOCK_SIZE):
		compressor = zlib.compressobj(ZLIB_LEVEL, zlib.DEFLATED, 15, 8, strategy)
		blocks.append(compressor.compress(raw[at:at + BLOCK_SIZE]) + compressor.flush())
	header = np.array([len(blocks), BLOCK_SIZE, len(raw) % BLOCK_SIZE] + [len(b) for b in blocks], '<u8')
	return header.tobytes() + b''.join(blocks)


class _XmlFile:
	"""A VTK XML file being assembled: the data arrays go to the appended block, compressed."""

	def __init__(self, kind):
		self.kind = kind
		self.lines = []
		self.blobs = []
		self.offset = 0

	def open(self, tag, **attributes):
		self.lines.append('<%s%s>' % (tag, ''.join(' %s="%s"' % (k, v) for k, v in attributes.items())))

	def close(self, tag):
		self.lines.append('</%s>' % tag)

	def array(self, name, values, entropyOnly=False):
		values = np.asarray(values)
		components = 1 if values.ndim == 1 else values.shape[1]
		blob = _compressed(values, entropyOnly)
		self.lines.append(
		        '<DataArray type="%s" Name="%s" NumberOfComponents="%d" format="appended" offset="%d"/>' %
		        (_VTK_TYPES[values.dtype], name, components, self.offset)
		)
		self.blobs.append(blob)
		self.offset += len(blob)

	def data(self, section, fields, **attributes):
		self.open(section, **attributes)
		for name, values in fields.items():
			self.array(name, values)
		self.close(section)

	def write(self, path):
		head = (
		        '<?xml version="1.0"?>\n<VTKFile type="%s" version="1.0" byte_order="LittleEndian" header_type="UInt64" '
		        'compressor="vtkZLibDataCompressor">\n<%s>\n' % (self.kind, self.kind)
		)
		with open(path, 'wb') as handle:
			handle.write((head + '\n'.join(self.lines) + '\n</%s>\n<AppendedData encoding="raw">\n_' % self.kind).encode())
			for blob in self.blobs:
				handle.write(blob)
			handle.write(b'\n</AppendedData>\n</VTKFile>\n')


def _indexType(largest):
	return np.int32 if largest < 2**31 else np.int64


def _writeSurfaces(path, particles, subdivisions, doublePoints):
	"""Closed surface meshes with their cell fields: a .vtu unstructured grid of quads."""
	points, connectivity, sizes, counts = _surfaceArrays(particles, subdivisions)
	rotations = particles.rotations()
	fields = particles.fields()
	fields['axis'] = rotations[:, :, 0]
	xml = _XmlFile('UnstructuredGrid')
	xml.open('Piece', NumberOfPoints=len(points), NumberOfCells=len(sizes))
	xml.open('Points')
	xml.array('Points', points if doublePoints else points.astype(np.float32), entropyOnly=True)
	xml.close('Points')
	xml.open('Cells')
	index = _indexType(len(connectivity))
	xml.array('connectivity', connectivity.astype(index))
	xml.array('offsets', np.cumsum(sizes).astype(index))
	xml.array('types', np.where(sizes == 4, 9, 5).astype(np.uint8))  # VTK_QUAD, VTK_TRIANGLE
	xml.close('Cells')
	xml.data('CellData', {name: np.repeat(values, counts, axis=0) for name, values in fields.items()}, Scalars='particle')
	xml.close('Piece')
	xml.write(path)


def _writeGlyphs(path, particles):
	"""One vertex per particle with its fields as point data: a .vtp polydata."""
	n = len(particles.ids)
	rotations = particles.rotations()
	fields = particles.fields()
	fields['orientation'] = particles.quat
	for k, name in enumerate(('axisX', 'axisY', 'axisZ')):
		fields[name] = rotations[:, :, k]
	fields['shapeTensor'] = (rotations * particles.halfLengths[:, None, :]).transpose(0, 2, 1).reshape(n, 9)
	xml = _XmlFile('PolyData')
	xml.open('Piece', NumberOfPoints=n, NumberOfVerts=n, NumberOfLines=0, NumberOfStrips=0, NumberOfPolys=0)
	xml.data('PointData', fields, Scalars='particle', Tensors='shapeTensor')
	xml.data('Points', {'Points': particles.pos})
	index = _indexType(n)
	xml.data('Verts', {'connectivity': np.arange(n, dtype=index), 'offsets': np.arange(1, n + 1, dtype=index)})
	xml.close('Piece')
	xml.write(path)


def _writeContacts(path, wanted):
	"""The contact network: a .vtp polydata of lines."""
	points, fields = _contactArrays(wanted)
	n = len(fields['particle1'])
	xml = _XmlFile('PolyData')
	xml.open('Piece', NumberOfPoints=len(points), NumberOfVerts=0, NumberOfLines=n, NumberOfStrips=0, NumberOfPolys=0)
	xml.data('Points', {'Points': points})
	index = _indexType(2 * n)
	xml.data('Lines', {'connectivity': np.arange(2 * n, dtype=index), 'offsets': 2 * np.arange(1, n + 1, dtype=index)})
	xml.data('CellData', fields, Scalars='normalForceMagnitude')
	xml.close('Piece')
	xml.write(path)


def writeSnapshot(files, mode='surface', subdivisions=DEFAULT_SUBDIVISIONS, ids=None, doublePoints=False):
	"""Write the current scene into the given files (no argument checks: :func:`vtk` and :class:`VtkSeries` check).

	:param dict files: {'particles': path, 'contacts': path}, either may be absent; the particles' file is an
	   unstructured grid (surface) or polydata (glyph), the contacts' polydata, whatever their names.
	:param mode, subdivisions, ids, doublePoints: as in :func:`vtk`.
	"""
	particles = _Particles(_particleBodies(ids))
	if 'particles' in files:
		if mode == 'surface':
			_writeSurfaces(files['particles'], particles, subdivisions, doublePoints)
		else:
			_writeGlyphs(files['particles'], particles)
	if 'contacts' in files:
		_writeContacts(files['contacts'], set(particles.ids.tolist()))


def writePvd(path, entries):
	"""A ParaView collection (.pvd) of the files [(time [s], path)], paths relative to the collection's folder."""
	folder = os.path.dirname(os.path.abspath(path))
	lines = ''.join('<DataSet timestep="%r" group="" part="0" file="%s"/>\n' % (float(t), os.path.relpath(os.path.abspath(f), folder)) for t, f in entries)
	with open(path, 'w') as handle:
		handle.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n<Collection>\n')
		handle.write(lines + '</Collection>\n</VTKFile>\n')


def _fileName(what, mode, step=None):
	"""particles.vtu / glyphs.vtp / contacts.vtp, with _<step> before the extension when a step is given."""
	stem = 'glyphs' if what == 'particles' and mode == 'glyph' else what
	return stem + ('' if step is None else '_%08d' % step) + ('.vtu' if stem == 'particles' else '.vtp')


# ---------------------------------------------------------------------------------------------------------------------
# Public writers


def vtk(path, what=WHAT, mode='surface', subdivisions=DEFAULT_SUBDIVISIONS, ids=None, doublePoints=False):
	"""Write the current scene as VTK XML files named after `path`: ``<path>_particles.vtu`` (surfaces) or
	``<path>_glyphs.vtp`` (glyphs), and ``<path>_contacts.vtp`` (their content: the module docstring).

	:param str path: base name of the files; its folder is created.
	:param what: 'particles', 'contacts', or a sequence of both.
	:param str mode: 'surface' (closed meshes) or 'glyph' (one point per particle).
	:param int subdivisions: mesh cells along a particle's shortest half-length, 1 to 64 (surface mode).
	:param ids: ids of the particles to write (a clump member stands for its clump) and whose contacts to write;
	   None: all particles.
	:param bool doublePoints: surface points in double precision rather than single.
	:return: {'particles': path, 'contacts': path} of the files written.
	:raise ValueError, TypeError: on bad arguments or a folder that cannot be created, before anything is written.
	"""
	path = _checkedPath(path, 'path')
	what, mode, subdivisions, ids = _checkedWhat(what), _checkedMode(mode), _checkedSubdivisions(subdivisions), _checkedIds(ids)
	_makeFolder(os.path.dirname(os.path.abspath(path)), 'path', path)
	files = {w: path + '_' + _fileName(w, mode) for w in what}
	writeSnapshot(files, mode, subdivisions, ids, bool(doublePoints))
	return files


class VtkSeries:
	"""A ParaView series in the folder `out`: each :meth:`write` adds a snapshot of the current step,
	``<out>/vtk/particles_<step>.vtu`` (``glyphs_<step>.vtp`` in glyph mode) and ``<out>/vtk/contacts_<step>.vtp``,
	to the collections ``<out>/particles.pvd`` (``glyphs.pvd``) and ``<out>/contacts.pvd``, which list every snapshot
	at its simulation time (ParaView plays them as an animation). A snapshot at a step not after the last one's (the
	run went back: ``O.load`` of an earlier scene, a new run) first drops the entries from that step on.

	:param str out: output folder (created).
	:param what, mode, subdivisions, ids, doublePoints: as in :func:`vtk`.
	:param str tag: if given, the series' entries are kept in ``O.tags[tag]``, saved with the scene (a loaded scene
	   continues its series), else in this object.
	:raise ValueError, TypeError: as :func:`vtk`.
	"""

	def __init__(self, out, what=WHAT, mode='surface', subdivisions=DEFAULT_SUBDIVISIONS, ids=None, doublePoints=False, tag=None):
		self.out = _checkedPath(out, 'out')
		self.what, self.mode, self.subdivisions = _checkedWhat(what), _checkedMode(mode), _checkedSubdivisions(subdivisions)
		self.ids, self.doublePoints, self.tag = _checkedIds(ids), bool(doublePoints), tag
		_makeFolder(os.path.join(self.out, 'vtk'), 'out', self.out)
		self._entries = []

	@property
	def entries(self):
		"""The snapshots so far: [(step, time [s], {what: file relative to out})]."""
		if self.tag is None:
			return list(self._entries)
		return [tuple(e) for e in json.loads(O.tags[self.tag])] if self.tag in O.tags.keys() else []

	def write(self, ids=None):
		"""Write a snapshot of the current step (of the particles `ids`, else of the series' ids; None: all) and update
		the collections; return {what: path} of the files written."""
		ids = self.ids if ids is None else _checkedIds(ids)
		_makeFolder(os.path.join(self.out, 'vtk'), 'out', self.out)
		names = {w: os.path.join('vtk', _fileName(w, self.mode, O.iter)) for w in self.what}
		files = {w: os.path.join(self.out, name) for w, name in names.items()}
		writeSnapshot(files, self.mode, self.subdivisions, ids, self.doublePoints)
		entries = [e for e in self.entries if e[0] < O.iter] + [(O.iter, O.time, names)]
		if self.tag is None:
			self._entries = entries
		else:
			O.tags[self.tag] = json.dumps(entries)
		for w in self.what:
			writePvd(
			        os.path.join(self.out,
			                     _fileName(w, self.mode).rsplit('.', 1)[0] + '.pvd'), [(t, os.path.join(self.out, f[w])) for _, t, f in entries]
			)
		return files


def VtkRecorder(out, iterPeriod=1000, what=WHAT, mode='surface', subdivisions=DEFAULT_SUBDIVISIONS, ids=None, doublePoints=False, label=''):
	"""An engine for ``O.engines`` that records a ParaView series (:class:`VtkSeries`) every `iterPeriod` steps and at
	its first step (step 0 when the run starts with it).

	:param str out: output folder: ``<out>/particles.pvd`` (``glyphs.pvd`` in glyph mode) and ``<out>/contacts.pvd``
	   list the snapshots in ``<out>/vtk/``. A relative path is taken from the working directory of the run.
	:param int iterPeriod: steps between snapshots, >= 1.
	:param what, mode, subdivisions, ids, doublePoints: as in :func:`vtk`.
	:param str label: the PyRunner's label.
	:return: a :yref:`PyRunner`. Put it after the integrator, as YADE's VTKRecorder
	   (``O.engines = engines(...) + [VtkRecorder(...)]``): the snapshot at step N then holds the positions after step
	   N's motion, the contact forces of step N, and O.time of step N as its time.
	:raise ValueError, TypeError: on bad arguments, or an `out` folder that cannot be created.

	Restart: the PyRunner's command holds the recorder's arguments and makes the series from them at each call, and the
	series' entries are kept in ``O.tags`` (key ``superellipsoid.export.vtk.<out>:<files>``), so a scene saved with
	``O.save`` and loaded in a fresh yade or a yade-batch job goes on recording into the same series without the script
	defining the recorder again: the collections keep the snapshots the saved run had written and replace those of
	another continuation. The package must be importable where the scene is loaded. Two recorders may share a folder
	if they write different files (surfaces and contacts in one, glyphs in the other). Particles of `ids` erased later
	are left out. The cost of a snapshot: SNAPSHOT_COST.
	"""
	iterPeriod = _checkedInteger(iterPeriod, 'iterPeriod', 1, meaning=' (steps between snapshots)')
	settings = dict(out=_checkedPath(out, 'out'), what=list(_checkedWhat(what)), mode=_checkedMode(mode), subdivisions=_checkedSubdivisions(subdivisions))
	settings.update(ids=_checkedIds(ids), doublePoints=bool(doublePoints))
	VtkSeries(**settings)  # makes the folder, or says why it cannot
	command = "__import__('superellipsoid.export', fromlist=['record']).record(%r)" % (settings,)
	return PyRunner(command=command, iterPeriod=iterPeriod, initRun=True, label=label)


def record(settings):
	"""Write one snapshot of a :func:`VtkRecorder` (whose PyRunner calls this with the recorder's arguments); particles
	of its ids that are no longer in the scene are left out."""
	tag = TAG_PREFIX + settings['out'] + ':' + ','.join(_fileName(w, settings['mode']) for w in settings['what'])
	settings = dict(settings)
	if settings['ids'] is not None:
		settings['ids'] = [i for i in settings['ids'] if i < len(O.bodies) and O.bodies[i] is not None]
	return VtkSeries(tag=tag, **settings).write()


def snapshotCost(count=10000, mode='surface', subdivisions=DEFAULT_SUBDIVISIONS, doublePoints=False, folder=None):
	"""Measure the size and time of a snapshot (particles and contacts) of `count` particles. Replaces the current
	scene (``O.reset()``) by a cubic lattice of super-ellipsoids, half of them ellipsoids (2, 1, 1) mm, half blocky
	(1.5, 1.2, 1) mm of shape indices (4, 3), in uniformly random orientations 2.6 mm apart, so that neighbours touch;
	one step of :func:`engines` makes their contacts.

	:param folder: where to write (a temporary folder, removed afterwards, if None).
	:return: dict: ``count``, ``contacts``, ``seconds`` (wall time of :func:`vtk`), ``particleBytes`` (the particles'
	   file), ``contactBytes``, ``bytesPerParticle`` (both files together, per particle).
	"""
	import shutil
	import tempfile
	from .bodies import superellipsoid
	from .engines import engines
	count = _checkedInteger(count, 'count', 1)
	O.reset()
	O.materials.append(_defaultFrictMat())
	rng = np.random.default_rng(1)
	side = int(math.ceil(count**(1 / 3) - 1e-9))
	spacing = 2.6e-3
	shapes = [((2e-3, 1e-3, 1e-3), (2, 2)), ((1.5e-3, 1.2e-3, 1e-3), (4, 3))]
	quaternions = rng.normal(size=(count, 4))
	for k in range(count):
		centre = (spacing * (k % side), spacing * (k // side % side), spacing * (k // side**2))
		O.bodies.append(superellipsoid(centre, *shapes[k % 2], orientation=quaternions[k]))
	O.engines = engines()
	O.dt = 1e-8
	O.run(1, True)
	where = folder or tempfile.mkdtemp(prefix='snapshotCost')
	try:
		start = time.time()
		files = vtk(os.path.join(where, 'cost'), mode=mode, subdivisions=subdivisions, doublePoints=doublePoints)
		seconds = time.time() - start
		sizes = {w: os.path.getsize(f) for w, f in files.items()}
	finally:
		if folder is None:
			shutil.rmtree(where, ignore_errors=True)
	contacts = sum(1 for i in O.interactions if i.isReal and getattr(i.phys, 'normalForce', Vector3.Zero).norm() > 0)
	return {
	        'count': count,
	        'contacts': contacts,
	        'seconds': seconds,
	        'particleBytes': sizes['particles'],
	        'contactBytes': sizes['contacts'],
	        'bytesPerParticle': (sizes['particles'] + sizes['contacts']) / count,
	}


def _defaultFrictMat():
	from yade.wrapper import FrictMat
	return FrictMat(young=1e7, poisson=0.3, density=2500, frictionAngle=0.5)


# ---------------------------------------------------------------------------------------------------------------------
# Text export and import

TEXT_HEADER = """# superellipsoid text export 1: one particle per line; lengths [m], orientation = unit quaternion qw qx qy qz (local to global)
# se x y z qw qx qy qz a b c s1 s2
# pse x y z qw qx qy qz a+ a- b+ b- c+ c- s1 s2 (poly-super-ellipsoid: half-lengths along +x, -x, ... of its shape's frame)
# sphere x y z qw qx qy qz r
# clump x y z qw qx qy qz volume Ix Iy Iz n x1 y1 z1 r1 ... (volume = mass/density [m^3], I = inertia/density [m^5], members in the clump's frame)
"""
"""The comment lines at the top of a :func:`textExport` file."""


def textExport(path, ids=None):
	"""Write the shapes and poses of particles (super-ellipsoids, spheres, clumps of spheres) to a text file, one line
	per particle (the format: the module docstring), numbers as repr (the same doubles read back).

	:param str path: the file; its folder is created.
	:param ids: ids of the particles (a clump member stands for its clump); None: all particles of O.bodies.
	:return: the number of particles written.
	:raise ValueError, TypeError: on bad ids, a clump with a member that is not a sphere or of a material without
	   density, or a path that cannot be written.
	"""
	path = _checkedPath(path, 'path')
	ids = _checkedIds(ids)
	rows = []
	for body in _particleBodies(ids):
		state, shape = body.state, body.shape
		q = state.ori
		pose = [*_vec(state.pos), q[3], q[0], q[1], q[2]]
		if isinstance(shape, PolySuperellipsoid):
			rows.append(['pse'] + pose + sixHalfLengths(shape) + [shape.shapeIndices[0], shape.shapeIndices[1]])
		elif isinstance(shape, Superellipsoid):
			rows.append(['se'] + pose + list(_vec(shape.halfLengths)) + [shape.shapeIndices[0], shape.shapeIndices[1]])
		elif body.isClump:
			members = [(O.bodies[m], se3) for m, se3 in shape.members.items()]
			density = members[0][0].material.density
			if not density > 0:
				raise ValueError(
				        "clump %d: its members' material has density %r, so its volume (mass / density) is undefined" % (body.id, density)
				)
			row = ['clump'] + pose + [state.mass / density] + [x / density for x in _vec(state.inertia)] + [len(members)]
			for member, se3 in members:
				row += list(_vec(se3[0])) + [_memberRadius(member, body)]
			rows.append(row)
		else:
			rows.append(['sphere'] + pose + [shape.radius])
	_makeFolder(os.path.dirname(os.path.abspath(path)), 'path', path)
	try:
		with open(path, 'w') as handle:
			handle.write(
			        TEXT_HEADER + ''.join(
			                ' '.join(v if isinstance(v, str) else repr(v) if isinstance(v, int) else repr(float(v))
			                         for v in row) + '\n'
			                for row in rows
			        )
			)
	except OSError as error:
		raise ValueError("path=%r: cannot write the file (%s)" % (path, error.strerror or error)) from None
	return len(rows)


def textImport(path, material=-1):
	"""Append the particles of a file written by :func:`textExport` to O.bodies; return their ids (a clump's id for a
	clump), in the file's order.

	:param str path: the file.
	:param material: as in :func:`superellipsoid.superellipsoid` (an id, a label, a Material or a callable; -1: the
	   last defined, or a default FrictMat); masses and inertias follow its density.
	:raise ValueError: for a file that cannot be read or a malformed line (naming the file and line); nothing is then
	   added to the scene.

	A super-ellipsoid is made by :func:`superellipsoid.superellipsoid`, a sphere by ``yade.utils.sphere``, both with
	the orientation as written; a clump from its member spheres (``O.bodies.appendClumped``, discretization 0), then
	given the written centre and orientation (the members where the file puts them) and the written volume and inertia
	times the density. A clump's centre must be the volume centroid of its members (as for clumps built with
	discretization 0, :func:`multisphere` among them), which YADE's clump keeps as its centre: otherwise ValueError.
	Where YADE's frame of the rebuilt members is not the identity of their written frame (a symmetry of the members: two
	axes reversed, or a rotation in a plane of equal moments), the clump's orientation is the written one composed with
	it: the same body, its members and inertia tensor in place.
	"""
	from yade import utils
	from .bodies import _material, polySuperellipsoidShape, superellipsoid, _body
	path = _checkedPath(path, 'path')
	try:
		with open(path) as handle:
			lines = handle.read().splitlines()
	except (OSError, UnicodeDecodeError) as error:
		raise ValueError("path=%r: cannot read the file (%s)" % (path, getattr(error, 'strerror', None) or error)) from None
	particles = [p for p in (_parsedLine(line, '%s:%d' % (path, number)) for number, line in enumerate(lines, start=1)) if p is not None]
	mat = _material(material)
	if mat.id < 0:
		O.materials.append(mat)  # so that the scene saves it
	ids = []
	try:
		for kind, pos, ori, data, where in particles:
			if kind == 'clump':
				ids.append(_importClump(pos, ori, data, mat, where))
				continue
			if kind == 'pse':
				body = _body(polySuperellipsoidShape(data[0], data[1]), pos, ori, mat, False, None, False, 1)
			else:
				body = superellipsoid(pos, data[0], data[1], material=mat) if kind == 'se' else utils.sphere(pos, data, material=mat)
			body.state.ori = body.state.refOri = ori  # as written, not normalised again
			ids.append(O.bodies.append(body))
	except Exception:
		for i in reversed(ids):
			O.bodies.erase(i, True)
		raise
	return ids


def _parsedLine(line, where):
	"""(kind, centre, orientation, shape data, where) of a line of a text file, None for a comment or blank line."""
	words = line.split()
	if not words or words[0].startswith('#'):
		return None
	kind, counts = words[0], {'se': 12, 'pse': 15, 'sphere': 8}
	if kind != 'clump' and kind not in counts:
		raise ValueError("%s: unknown kind %r (se, pse, sphere or clump)" % (where, kind))
	try:
		numbers = [float(w) for w in words[1:]]
	except ValueError as error:
		raise ValueError("%s: %s" % (where, error)) from None
	if kind == 'clump':
		n = int(numbers[11]) if len(numbers) >= 12 and numbers[11] == int(numbers[11]) else 0
		if n < 1 or len(numbers) != 12 + 4 * n:
			raise ValueError("%s: a clump line is 'clump x y z qw qx qy qz volume Ix Iy Iz n' and n times 'x y z r'" % where)
	elif len(numbers) != counts[kind]:
		raise ValueError("%s: a %s line has %d numbers, this one %d" % (where, kind, counts[kind], len(numbers)))
	if not all(math.isfinite(x) for x in numbers):
		raise ValueError("%s: not a finite number" % where)
	q = numbers[3:7]
	if abs(sum(x * x for x in q) - 1) > 1e-9:
		raise ValueError("%s: the orientation (qw qx qy qz) = %r is not a unit quaternion" % (where, tuple(q)))
	pos, ori = Vector3(*numbers[:3]), Quaternion(*q)
	if kind in ('se', 'pse'):
		data = (numbers[7:-2], numbers[-2:])
		if min(data[0]) <= 0 or min(data[1]) < 2:
			raise ValueError("%s: half-lengths must be > 0 and shape indices >= 2, got %r, %r" % (where, data[0], data[1]))
	elif kind == 'sphere':
		data = numbers[7]
		if data <= 0:
			raise ValueError("%s: the radius must be > 0, got %r" % (where, data))
	else:
		members = np.array(numbers[12:]).reshape(n, 4)
		data = (numbers[7], numbers[8:11], members)
		if data[0] <= 0 or min(data[1]) <= 0 or members[:, 3].min() <= 0:
			raise ValueError("%s: the volume, the inertia and the member radii must be > 0" % where)
		weights = members[:, 3]**3
		centroid = (members[:, :3] * weights[:, None]).sum(0) / weights.sum()
		if n > 1 and np.abs(centroid).max() > 1e-9 * (np.abs(members[:, :3]).max() + members[:, 3].max()):
			raise ValueError(
			        "%s: the clump's centre is not the volume centroid of its members (off by %r m in its frame), which a YADE clump keeps as its centre"
			        % (where, tuple(centroid))
			)
	return kind, pos, ori, data, where


def _importClump(pos, ori, data, material, where):
	"""Append a clump of spheres (local centres members[:, :3], radii members[:, 3]) at the written centre and
	orientation, with the written volume and geometric inertia times the density; return its id."""
	from yade import utils
	from yade.minieigenHP import Matrix3
	volume, inertia, members = data
	local, radii = members[:, :3], members[:, 3]
	# Members laid out about the origin in their written frame: YADE's frame of them is the identity up to rounding (the
	# written pose is then kept exactly) or a symmetry of theirs, e.g. two axes reversed (the signs of Eigen's
	# eigenvectors follow the rounding; YADE keeps each member's centre in its frame hidden from Python), composed with
	# the written orientation so that the members land where the file puts them.
	clumpId, memberIds = O.bodies.appendClumped([utils.sphere(Vector3(*c), float(r), material=material) for c, r in zip(local, radii)], discretization=0)
	clump = O.bodies[clumpId]
	state = clump.state
	frame = np.array(state.ori.toRotationMatrix()) if len(members) > 1 else np.eye(3)
	shift = np.array(_vec(state.pos)) if len(members) > 1 else np.zeros(3)
	localInertia = frame.T @ np.diag(inertia) @ frame
	if np.abs(localInertia - np.diag(np.diag(localInertia))).max() > 1e-9 * max(inertia):
		O.bodies.erase(clumpId, True)
		raise ValueError("%s: the members have equal moments where the clump's inertia %r has not: no frame fits both" % (where, tuple(inertia)))
	if np.abs(frame - np.eye(3)).max() < 1e-12 and np.abs(shift).max() < 1e-12 * (np.abs(local).max() + radii.max()):
		state.ori, state.pos = ori, pos
	else:
		target = rotationMatrices([[ori[3], ori[0], ori[1], ori[2]]])[0]
		state.ori = Quaternion(Matrix3(*(target @ frame).ravel())).normalized()
		state.pos = Vector3(*(np.array(_vec(pos)) + target @ shift))
	state.mass = volume * material.density
	state.inertia = Vector3(*(np.diag(localInertia) * material.density))
	state.refPos, state.refOri = state.pos, state.ori
	relative = clump.shape.members
	for memberId in memberIds:  # their orientations follow the clump's at its first step, as for any new clump
		member = O.bodies[memberId].state
		member.pos = member.refPos = state.pos + state.ori * relative[memberId][0]
	clump.material = material  # as multisphere does: yade.mpy reads every body's material
	clump.aspherical = bool(np.ptp(inertia) > 0)
	return clumpId
