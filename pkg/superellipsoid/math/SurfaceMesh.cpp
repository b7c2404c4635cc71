#include "SurfaceMesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sqmath {

namespace {

	using Index3 = std::array<int, 3>;

	// Lattice counts per axis: `subdivisions` along the shortest half-length (the mean of an axis' two sides), the others
	// in proportion, up to twice it (a flat shape's rim and an elongated one's ends are where the curvature is: they keep
	// the full count).
	Index3 latticeCounts(const ShapeParams& p, int subdivisions)
	{
		const Vec3 halfLengths = 0.5 * (p.halfLengths + negativeSideHalfLengths(p));
		Index3     counts;
		for (int axis = 0; axis < 3; ++axis) {
			const long proportional = std::lround(subdivisions * halfLengths[axis] / halfLengths.minCoeff());
			counts[axis]            = int(std::min<long>(proportional, 2 * subdivisions));
		}
		return counts;
	}

	// Lattice coordinate in [-1, 1] of step i of n: equal angles for round profiles (index 2), equal lengths for flat ones.
	double warped(int i, int n, double shapeIndex)
	{
		const double t     = 2.0 * i / n - 1;
		const double angle = std::atan(1.0) * 2 / shapeIndex; // pi/4 at index 2, towards 0 as the profile flattens
		return std::tan(angle * t) / std::tan(angle);
	}

	// Index of each lattice point on the box surface, created on first use, so that faces share their edge points.
	class LatticeVertices {
	public:
		LatticeVertices(const ShapeParams& p, const Index3& counts, SurfaceMesh& mesh)
		        : p(p)
		        , counts(counts)
		        , mesh(mesh)
		        , index(size_t(counts[0] + 1) * (counts[1] + 1) * (counts[2] + 1), -1)
		{
		}

		int at(const Index3& i)
		{
			int& slot = index[(size_t(i[0]) * (counts[1] + 1) + i[1]) * (counts[2] + 1) + i[2]];
			if (slot < 0) {
				slot = int(mesh.vertices.size());
				mesh.vertices.push_back(surfacePointTowards(i));
			}
			return slot;
		}

	private:
		Vec3 surfacePointTowards(const Index3& i) const
		{
			const double s[3] = { p.s2, p.s2, p.s1 }; // the x-y profile follows s2, the z profile s1
			Vec3         ray;
			for (int axis = 0; axis < 3; ++axis) {
				const double t = warped(i[axis], counts[axis], s[axis]);
				ray[axis]      = (t < 0 ? negativeSideHalfLengths(p) : p.halfLengths)[axis] * t;
			}
			if (!hasOctantOffset(p)) return ray / gauge(p, ray);          // the gauge is homogeneous of degree 1: this lands on the surface
			return p.octantOrigin + ray / gauge(p, p.octantOrigin + ray); // from the octant origin, where it is homogeneous
		}

		const ShapeParams& p;
		const Index3&      counts;
		SurfaceMesh&       mesh;
		std::vector<int>   index;
	};

	// Two triangles per lattice cell on the face normal to `axis` at its low (side 0) or high end, outward wound.
	void addFace(LatticeVertices& lattice, const Index3& counts, int axis, int side, SurfaceMesh& mesh)
	{
		const int u = (axis + 1) % 3, v = (axis + 2) % 3; // e_u x e_v = e_axis
		for (int i = 0; i < counts[u]; ++i)
			for (int j = 0; j < counts[v]; ++j) {
				auto corner = [&](int di, int dj) {
					Index3 at;
					at[axis] = side * counts[axis];
					at[u]    = i + di;
					at[v]    = j + dj;
					return lattice.at(at);
				};
				int q[4] = { corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1) }; // counter-clockwise seen from +axis
				if (side == 0) std::swap(q[1], q[3]);
				mesh.triangles.push_back({ q[0], q[1], q[2] });
				mesh.triangles.push_back({ q[0], q[2], q[3] });
			}
	}

	// Analytic outward normals; where the gradient gives none, the area-weighted normal of the adjacent triangles.
	void setNormals(const ShapeParams& p, SurfaceMesh& mesh)
	{
		mesh.normals.resize(mesh.vertices.size());
		std::vector<Vec3> fallback(mesh.vertices.size(), Vec3::Zero());
		for (const auto& t : mesh.triangles) {
			const Vec3 areaNormal = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
			for (int k : t)
				fallback[k] += areaNormal;
		}
		for (size_t k = 0; k < mesh.vertices.size(); ++k) {
			const Vec3 analytic = outwardNormal(p, mesh.vertices[k]);
			mesh.normals[k]     = analytic.allFinite() && analytic.squaredNorm() > 0.5 ? analytic : fallback[k].normalized();
		}
	}

} // namespace

SurfaceMesh surfaceMesh(const ShapeParams& p, int subdivisions)
{
	if (subdivisions < 1 || subdivisions > maxMeshSubdivisions)
		throw std::invalid_argument(
		        "surface mesh subdivisions = " + std::to_string(subdivisions) + " outside the supported range [1, "
		        + std::to_string(maxMeshSubdivisions) + "]");
	const Index3    counts = latticeCounts(p, subdivisions);
	SurfaceMesh     mesh;
	LatticeVertices lattice(p, counts, mesh);
	for (int axis = 0; axis < 3; ++axis)
		for (int side = 0; side < 2; ++side)
			addFace(lattice, counts, axis, side, mesh);
	setNormals(p, mesh);
	return mesh;
}

double enclosedVolume(const SurfaceMesh& mesh)
{
	double sixfold = 0;
	for (const auto& t : mesh.triangles)
		sixfold += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
	return sixfold / 6;
}

} // namespace sqmath
