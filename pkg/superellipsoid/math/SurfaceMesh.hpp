// Closed triangle mesh of a super-ellipsoid surface, for drawing (GUI) and export (VTK). Eigen only.
#pragma once
#include "SuperellipsoidGeometry.hpp"

#include <array>
#include <vector>

namespace sqmath {

// Vertices on the surface (local frame, m) with outward unit normals, and triangles wound counter-clockwise seen from
// outside. Every edge is shared by exactly two triangles and no vertex is repeated (no seams, single pole points).
struct SurfaceMesh {
	std::vector<Vec3>               vertices;
	std::vector<Vec3>               normals;
	std::vector<std::array<int, 3>> triangles;
};

// Largest subdivision count per box axis accepted by surfaceMesh.
constexpr int maxMeshSubdivisions = 64;

// The mesh is a box lattice around the shape projected radially (from the octant origin) onto its surface: vertices stay evenly spread on blocky
// shapes (Barr's angles bunch them at the edges) and on round ones (the lattice is warped towards equal angles as the
// shape index falls to 2). `subdivisions` (1 to maxMeshSubdivisions) is the count along the shortest half-length; the
// other axes get counts in proportion to their half-lengths, up to twice it.
// Throws std::invalid_argument for a subdivision count outside that range.
SurfaceMesh surfaceMesh(const ShapeParams& p, int subdivisions);

// Volume enclosed by a closed, outward-wound triangle mesh (divergence theorem) [m^3].
double enclosedVolume(const SurfaceMesh& mesh);

} // namespace sqmath
