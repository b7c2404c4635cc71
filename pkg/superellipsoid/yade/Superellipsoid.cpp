#include "Superellipsoid.hpp"
#include "AbiGuard.hpp"
#include "Conversions.hpp"
#include "FunctorErrors.hpp"
#include "SuperellipsoidLaw.hpp"
#include <core/Aabb.hpp>
#include <core/InteractionLoop.hpp>
#include <core/Scene.hpp>
#include <pkg/common/Facet.hpp>
#include <pkg/common/Sphere.hpp>
#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <stdexcept>
#include <superellipsoid/math/PairContact.hpp>
#include <superellipsoid/math/SurfaceMesh.hpp>

namespace yade {

YADE_PLUGIN((Superellipsoid)(PolySuperellipsoid)(Bo1_Superellipsoid_Aabb)(SuperellipsoidCollider));

void Superellipsoid::rebuild()
{
	const std::string error = sqmath::validationError(toMath(halfLengths), shapeIndices[0], shapeIndices[1]);
	if (!error.empty()) {
		// Keep the shape usable: restore the last valid values before reporting.
		halfLengths  = toYade(shapeParams.halfLengths);
		shapeIndices = Vector2r(shapeParams.s1, shapeParams.s2);
		throw std::invalid_argument("Superellipsoid: " + error + " (previous values kept)");
	}
	setShape(sqmath::ShapeParams { toMath(halfLengths), shapeIndices[0], shapeIndices[1] }, Quaternionr::Identity());
}

void Superellipsoid::setShape(const sqmath::ShapeParams& params, const Quaternionr& shapeFrame)
{
	shapeParams     = params;
	enclosingRadius = sqmath::boundingRadius(shapeParams);
	frame           = shapeFrame;
	framed          = !(shapeFrame.coeffs() == Quaternionr::Identity().coeffs());
}

sqmath::Vec3 Superellipsoid::toShapeFrame(const Vector3r& v) const { return toMath(framed ? Vector3r(frame.conjugate() * v) : v); }
Vector3r     Superellipsoid::toBodyFrame(const sqmath::Vec3& v) const { return framed ? Vector3r(frame * toYade(v)) : toYade(v); }

bool Superellipsoid::isSphere() const
{
	return sqmath::isOrdinary(shapeParams) && halfLengths[0] == halfLengths[1] && halfLengths[1] == halfLengths[2] && shapeIndices[0] == 2
	        && shapeIndices[1] == 2;
}

Real     Superellipsoid::volume() const { return sqmath::volume(shapeParams); }
Vector3r Superellipsoid::principalInertia(Real density) const { return toYade(sqmath::principalInertia(shapeParams, density)); }
Real     Superellipsoid::insideOutside(const Vector3r& p) const { return sqmath::insideOutside(shapeParams, toShapeFrame(p)); }
Vector3r Superellipsoid::gradient(const Vector3r& p) const { return toBodyFrame(sqmath::insideOutsideGradient(shapeParams, toShapeFrame(p))); }
Vector3r Superellipsoid::normal(const Vector3r& p) const { return toBodyFrame(sqmath::outwardNormal(shapeParams, toShapeFrame(p))); }
Vector3r Superellipsoid::supportPoint(const Vector3r& d) const { return toBodyFrame(sqmath::supportPoint(shapeParams, toShapeFrame(d))); }
Vector3r Superellipsoid::surfacePoint(Real eta, Real omega) const { return toBodyFrame(sqmath::surfacePoint(shapeParams, eta, omega)); }

boost::python::tuple Superellipsoid::surfaceMesh(int subdivisions) const
{
	const sqmath::SurfaceMesh mesh = sqmath::surfaceMesh(shapeParams, subdivisions);
	boost::python::list       vertices, triangles;
	for (const auto& v : mesh.vertices)
		vertices.append(toBodyFrame(v));
	for (const auto& t : mesh.triangles)
		triangles.append(boost::python::make_tuple(t[0], t[1], t[2]));
	return boost::python::make_tuple(vertices, triangles);
}

void PolySuperellipsoid::rebuild()
{
	const sqmath::ShapeParams& old   = params();
	const std::string          error = sqmath::validationError(toMath(halfLengths), toMath(negativeHalfLengths), shapeIndices[0], shapeIndices[1]);
	if (!error.empty()) {
		halfLengths         = toYade(old.halfLengths);
		negativeHalfLengths = toYade(sqmath::negativeSideHalfLengths(old));
		shapeIndices        = Vector2r(old.s1, old.s2);
		throw std::invalid_argument("PolySuperellipsoid: " + error + " (previous values kept)");
	}
	const sqmath::ShapeParams      shape = sqmath::polySuperellipsoid(toMath(halfLengths), toMath(negativeHalfLengths), shapeIndices[0], shapeIndices[1]);
	const sqmath::PrincipalInertia axes  = sqmath::principalInertiaAxes(shape, 1);
	// The principal axes are the body's: x_body = axes^T x_shape.
	setShape(shape, Quaternionr(Matrix3r(axes.axes.transpose())).normalized());
}

Matrix3r PolySuperellipsoid::inertiaTensor(Real density) const { return Matrix3r(sqmath::inertiaTensor(params(), density)); }

Real Superellipsoid::overlapDepth(
        const Vector3r&       position,
        const Quaternionr&    orientation,
        const Superellipsoid& other,
        const Vector3r&       otherPosition,
        const Quaternionr&    otherOrientation) const
{
	const sqmath::Pose mine { toMath(position), toMath(shapeOrientation(orientation.normalized())) },
	        theirs { toMath(otherPosition), toMath(other.shapeOrientation(otherOrientation.normalized())) };
	return sqmath::overlapDepth(shapeParams, mine, other.params(), theirs);
}

namespace functorErrors {
	namespace {
		std::mutex  mutex;
		std::string first;
	}

	void record(const std::string& message) noexcept
	{
		try {
			const std::lock_guard<std::mutex> lock(mutex);
			if (first.empty()) first = message;
		} catch (...) { // out of memory: the error cannot be kept
		}
	}

	void rethrowRecorded()
	{
		std::string message;
		{
			const std::lock_guard<std::mutex> lock(mutex);
			message.swap(first);
		}
		if (!message.empty()) throw std::runtime_error(message);
	}
}

void Bo1_Superellipsoid_Aabb::go(const shared_ptr<Shape>& shape, shared_ptr<Bound>& bound, const Se3r& se3, const Body* body)
{
	functorErrors::guarded("Bo1_Superellipsoid_Aabb", [&] {
		auto&              se     = static_cast<Superellipsoid&>(*shape);
		const Quaternionr& q      = se3.orientation;
		const Quaternionr  shapeQ = se.shapeOrientation(q);
		// A periodic cell's collider sorts in the cell's unsheared frame: the extents along the rows of the inverse shear.
		const bool         periodic = scene->isPeriodic;
		const sqmath::Mat3 frame    = periodic ? sqmath::Mat3(scene->cell->getUnshearTrsf()) : sqmath::Mat3::Identity();
		// Extents from the centre towards +axes and -axes: the same for a mirror-symmetric shape.
		const bool symmetric = sqmath::isMirrorSymmetric(se.params());
		Vector3r   upper     = toYade(sqmath::supportValues(se.params(), toMath(shapeQ), frame));
		Vector3r   lower     = symmetric ? upper : toYade(sqmath::supportValues(se.params(), toMath(shapeQ), -frame));
		if (rotationMargin > 0) {
			const Vector3r sphere = se.boundingRadius() * toYade(frame.rowwise().norm());
			upper                 = (upper + rotationMargin * sphere).cwiseMin(sphere);
			lower                 = (lower + rotationMargin * sphere).cwiseMin(sphere);
		}
		if (aabbEnlargeFactor > 0) {
			upper *= aabbEnlargeFactor;
			lower *= aabbEnlargeFactor;
		}
		if (boundOrientations && body && size_t(body->id) < boundOrientations->size()) (*boundOrientations)[body->id] = q; // distinct ids: no race
		if (!bound) bound = shared_ptr<Bound>(new Aabb);
		const Vector3r centre = periodic ? scene->cell->unshearPt(se3.position) : se3.position;
		bound->min            = centre - lower;
		bound->max            = centre + upper;
	});
}

} // namespace yade

namespace yade {

namespace {
	// Narrowest width [m] of a periodic cell: the distance between its opposite faces, volume / face area.
	Real narrowestCellWidth(const Cell& cell)
	{
		const Matrix3r& h     = cell.hSize;
		Real            width = std::numeric_limits<Real>::infinity();
		for (int k = 0; k < 3; ++k)
			width = math::min(width, math::abs(h.determinant()) / h.col((k + 1) % 3).cross(h.col((k + 2) % 3)).norm());
		return width;
	}

	// Radius [m] of the sphere enclosing a sphere or super-ellipsoid body (0 for other shapes).
	Real enclosingRadiusOf(const Shape* shape)
	{
		if (const auto* s = dynamic_cast<const Sphere*>(shape)) return s->radius;
		if (const auto* s = dynamic_cast<const Superellipsoid*>(shape)) return s->boundingRadius();
		return 0;
	}

	bool holdsSuperellipsoids(const Scene& scene)
	{
		for (const auto& b : *scene.bodies)
			if (b && dynamic_cast<const Superellipsoid*>(b->shape.get())) return true;
		return false;
	}

	// Smallest sphere radius or super-ellipsoid half-length in the scene (infinity if none).
	Real smallestParticleSize(const Scene& scene)
	{
		Real size = std::numeric_limits<Real>::infinity();
		for (const auto& b : *scene.bodies) {
			if (!b || !b->shape) continue;
			if (const auto* s = dynamic_cast<const Sphere*>(b->shape.get())) size = math::min(size, s->radius);
			if (const auto* s = dynamic_cast<const Superellipsoid*>(b->shape.get()))
				size = math::min(size, sqmath::smallestHalfLength(s->params()));
		}
		return size;
	}
}

namespace {
	using EdgeKey = std::array<long long, 6>;

	// An edge's key, independent of its direction: both endpoints on a 1e-9 m lattice, lower one first.
	EdgeKey edgeKey(const Vector3r& a, const Vector3r& b)
	{
		std::array<long long, 3> ka, kb;
		for (int i = 0; i < 3; ++i) {
			ka[i] = std::llround(a[i] * 1e9);
			kb[i] = std::llround(b[i] * 1e9);
		}
		if (kb < ka) std::swap(ka, kb);
		return { ka[0], ka[1], ka[2], kb[0], kb[1], kb[2] };
	}

	struct FacetEdge {
		Body::id_t id;
		int        edge;
		Vector3r   normal;
	};

	// The coplanar-edge table of FacetColliderInfo for the scene's facets.
	std::vector<unsigned char> findCoplanarFacetEdges(const Scene& scene)
	{
		std::vector<unsigned char>                masks(scene.bodies->size(), 0);
		std::map<EdgeKey, std::vector<FacetEdge>> edges;
		for (const auto& b : *scene.bodies) {
			if (!b) continue;
			if (!isFacet(*b)) continue;
			const auto* f = static_cast<const Facet*>(b->shape.get());
			Vector3r    v[3];
			for (int i = 0; i < 3; ++i)
				v[i] = b->state->pos + b->state->ori * f->vertices[i];
			const Vector3r n = (v[1] - v[0]).cross(v[2] - v[0]).normalized();
			for (int i = 0; i < 3; ++i)
				edges[edgeKey(v[i], v[(i + 1) % 3])].push_back({ b->id, i, n });
		}
		for (const auto& entry : edges) {
			const auto& shared = entry.second;
			if (shared.size() != 2 || math::abs(shared[0].normal.dot(shared[1].normal)) < 1 - 1e-9) continue;
			for (const auto& e : shared)
				masks[e.id] |= static_cast<unsigned char>(1u << e.edge);
		}
		return masks;
	}

	// Which facet bodies the scene holds (ids and objects): changes when facets are added, erased or replaced at the same
	// ids (yade.mpy erases and re-inserts them when it splits the scene).
	size_t facetSignature(const Scene& scene)
	{
		size_t signature = scene.bodies->size();
		for (const auto& b : *scene.bodies)
			if (b && isFacet(*b)) signature = signature * 1000003u ^ (size_t(b->id) * 31u + reinterpret_cast<std::uintptr_t>(b.get()));
		return signature;
	}
}

void SuperellipsoidCollider::action()
{
	refuseInvalidScene();
	const size_t facets = facetSignature(*scene);
	if (!coplanarEdges || facets != facetsOfTable) {
		coplanarEdges = boost::make_shared<const std::vector<unsigned char>>(findCoplanarFacetEdges(*scene));
		facetsOfTable = facets;
	}
	if (superellipsoidVerletDist != 0 && holdsSuperellipsoids(*scene)) {
		verletDist               = superellipsoidVerletDist;
		superellipsoidVerletDist = 0;
	}
	if (verletDist < 0) {
		const Real size = smallestParticleSize(*scene);
		verletDist      = math::isinf(size) ? 0 : math::abs(verletDist) * size;
	}
	boundOrientations.resize(scene->bodies->size(), Quaternionr::Identity());
	recordRestingFacets();
	shareWithFunctors();
	wakeSetAsidePairs(*scene); // before the bounds are remade: nothing set aside survives into the new stride
	InsertionSortCollider::action();
	functorErrors::rethrowRecorded();
	rotatingBodies.clear();
	for (const auto& b : *scene->bodies)
		if (b && b->bound && dynamic_cast<const Superellipsoid*>(b->shape.get())) rotatingBodies.push_back(b->id);
}

namespace {
	// The plugin's law takes young, poisson, density and frictionAngle of FrictMat: another material would abort YADE's
	// physics dispatch (ElastMat) or have what it adds ignored (CohFrictMat's cohesion, ViscElMat's own law).
	std::runtime_error unservedMaterial(const Body& b)
	{
		const std::string kind = b.material->getClassName();
		return std::runtime_error(
		        "SuperellipsoidCollider: body " + std::to_string(b.id) + " has a " + kind + " material; the plugin's contact law "
		        + "(Ip2_FrictMat_FrictMat_SuperellipsoidPhys) serves FrictMat (young, poisson, density, frictionAngle) only"
		        + (dynamic_cast<const FrictMat*>(b.material.get()) ? ", and would ignore what " + kind + " adds" : "") + ": give it a FrictMat");
	}
}

void SuperellipsoidCollider::refuseInvalidScene() const
{
	// Two bodies can touch through two of their periodic images once the cell is narrower than twice their span, and
	// the scene keeps one interaction per pair: a missed contact, silently.
	const Real cellWidth = scene->isPeriodic ? narrowestCellWidth(*scene->cell) : std::numeric_limits<Real>::infinity();
	for (const auto& b : *scene->bodies) {
		if (!b) continue;
		if (!b->state->pos.allFinite() || !b->state->ori.coeffs().allFinite())
			throw std::runtime_error(
			        "SuperellipsoidCollider: body " + std::to_string(b->id) + " has a non-finite position or orientation (state.pos, state.ori)");
		if (b->material && b->material->getClassIndex() != FrictMat::getClassIndexStatic()) throw unservedMaterial(*b);
		if (4 * enclosingRadiusOf(b->shape.get()) > cellWidth)
			throw std::runtime_error(
			        "SuperellipsoidCollider: body " + std::to_string(b->id) + " (enclosing radius "
			        + std::to_string(enclosingRadiusOf(b->shape.get())) + " m) is too large for the periodic cell of width "
			        + std::to_string(cellWidth) + " m: the cell must be at least 4 enclosing radii wide, else two bodies touch through two images");
	}
	for (const auto& e : scene->engines)
		if (const auto* loop = dynamic_cast<const InteractionLoop*>(e.get()))
			for (const auto& f : loop->physDispatcher->functors)
				if (const auto* ip2 = dynamic_cast<const Ip2_FrictMat_FrictMat_SuperellipsoidPhys*>(f.get()))
					ip2->requireUsableWith(*loop->geomDispatcher);
}

// The bound functors get the rotation margin and the per-body orientation record, the facet contact functors the table of
// coplanar facet edges and the stride (set here, serially, before the parallel loops that read them).
void SuperellipsoidCollider::shareWithFunctors()
{
	const bool stride = verletDist > 0 && !scene->isPeriodic; // without stride the collider runs every step
	const Real margin = verletDist > 0 ? rotationMargin : 0;
	for (const auto& f : boundDispatcher->functors)
		if (auto* bo1 = dynamic_cast<Bo1_Superellipsoid_Aabb*>(f.get())) {
			bo1->rotationMargin    = margin;
			bo1->boundOrientations = &boundOrientations;
		}
	facetFunctors.clear();
	for (const auto& e : scene->engines)
		if (const auto* loop = dynamic_cast<const InteractionLoop*>(e.get()))
			for (const auto& f : loop->geomDispatcher->functors)
				if (auto* facetFunctor = dynamic_cast<FacetColliderInfo*>(f.get())) {
					facetFunctor->table             = coplanarEdges;
					facetFunctor->strideWakesPairs  = stride;
					facetFunctor->strideStep        = scene->iter;
					facetFunctor->strideRotation    = margin;
					facetFunctor->boundOrientations = &boundOrientations;
					facetFunctor->facetAtRest       = &facetAtRest;
					facetFunctors.push_back(f);
				}
}

// The facets at rest now (not dynamic, no velocity), recorded with their poses while the stride is active: until the
// next run they do not move, or isActivated starts it.
void SuperellipsoidCollider::recordRestingFacets()
{
	restingFacets.clear();
	facetAtRest.assign(scene->bodies->size(), 0);
	if (!(verletDist > 0) || scene->isPeriodic) return;
	for (const auto& b : *scene->bodies) {
		if (!b || b->isDynamic() || !isFacet(*b)) continue;
		const State& s = *b->state;
		if (s.vel != Vector3r::Zero() || s.angVel != Vector3r::Zero()) continue;
		const auto& v = static_cast<const Facet&>(*b->shape).vertices;
		restingFacets.push_back({ b->id, s.pos, s.ori, b->shape.get(), { v[0], v[1], v[2] } });
		facetAtRest[b->id] = 1;
	}
}

// Whether a facet recorded at rest has moved, changed its vertices, got a velocity or gone.
bool SuperellipsoidCollider::restingFacetMoved() const
{
	for (const RestingFacet& f : restingFacets) {
		if (size_t(f.id) >= scene->bodies->size()) return true;
		const auto& b = (*scene->bodies)[f.id];
		if (!b || b->shape.get() != f.shape || b->isDynamic()) return true;
		const auto*  facet = static_cast<const Facet*>(f.shape);
		const State& s     = *b->state;
		// NewtonIntegrator normalises every orientation each step: a turn of round-off (1 - |q0.q| below 1e-15, under
		// 5e-8 rad) is no move
		if (s.pos != f.pos || 1 - math::abs(s.ori.dot(f.ori)) > 1e-15 || s.vel != Vector3r::Zero() || s.angVel != Vector3r::Zero()) return true;
		for (int k = 0; k < 3; ++k)
			if (facet->vertices[k] != f.vertices[k]) return true;
	}
	return false;
}

// Whether a body is farther from its bound's reference than its sweep length along an axis: moved since the last
// integration (from Python, between two steps), which NewtonIntegrator's maximum, read by InsertionSortCollider, has
// not seen.
bool SuperellipsoidCollider::movedUnseen() const
{
	for (const auto& b : *scene->bodies) {
		if (!b || !b->bound) continue;
		const Real displaced = (b->state->pos - b->bound->refPos).cwiseAbs().maxCoeff();
		if (displaced > 0 && displaced >= b->bound->sweepLength) return true; // NewtonIntegrator's test
	}
	return false;
}

// The facet functors it shared its stride with learn that it still watches, in this step.
void SuperellipsoidCollider::markWatched()
{
	for (const auto& weak : facetFunctors)
		if (const auto f = weak.lock())
			if (auto* facetFunctor = dynamic_cast<FacetColliderInfo*>(f.get())) facetFunctor->strideStep = scene->iter;
}

long FacetColliderInfo::pairsSetAside() const
{
	long n = 0;
	for (const Count& c : setAsideCounts)
		n += c.n;
	return n;
}

void wakeSetAsidePairs(Scene& scene)
{
	for (const auto& I : *scene.interactions)
		if (!I->functorCache.geomExists && I->functorCache.geom) I->functorCache.geomExists = true;
}

bool SuperellipsoidCollider::isActivated()
{
	markWatched();
	if (InsertionSortCollider::isActivated()) return true;
	// rotated by more than the margin: |q0.q| = cos(angle / 2) below cos(margin / 2), without an acos per body
	const Real cosHalfMargin = math::cos(0.5 * rotationMargin);
	for (const Body::id_t id : rotatingBodies) {
		if (size_t(id) >= scene->bodies->size()) return true; // bodies cleared since the last run
		const auto& b = (*scene->bodies)[id];
		if (b && math::abs(boundOrientations[id].dot(b->state->ori)) < cosHalfMargin) return true;
	}
	return !restingFacets.empty() && (restingFacetMoved() || movedUnseen());
}

} // namespace yade
