// Contact of a super-ellipsoid with the boundaries of a scene: planes (walls), triangles (facets) and solid boxes.
// Needs only Eigen.
#pragma once
#include "ContactPoint.hpp"

namespace sqmath {

// A super-ellipsoid (body 2) against the plane through planePoint with unit normal planeNormal, the half-space behind
// the plane being solid; body 1 is the plane. Deepest point = support point along -planeNormal; depth measured along
// planeNormal; contactPoint = the deepest point; normal = planeNormal.
ContactPoint superellipsoidPlane(const ShapeParams& s, const Pose& p, const Vec3& planePoint, const Vec3& planeNormal);

// A super-ellipsoid (body 2) against the triangle v0 v1 v2 (body 1, two-sided, zero thickness): face, edge and vertex
// contacts. normal points from the triangle towards the particle. Bit i of coplanarEdges marks edge (v_i, v_{i+1}) as
// shared with a coplanar neighbour: of the facets of a flat region (a split rectangle) only the one holding the deepest
// point of the merged face returns the contact, with that point's depth; the others return none (not overlapping).
// Exact for convex merged faces whose facets' angles at the ends of each shared edge are at most 90 degrees.
ContactPoint superellipsoidTriangle(const ShapeParams& s, const Pose& p, const Vec3& v0, const Vec3& v1, const Vec3& v2, unsigned coplanarEdges = 0);

// A lower bound on the distance between the placed super-ellipsoid and the triangle v0 v1 v2 [m]; <= 0 when they may
// touch. The plane through the triangle's point nearest the particle's centre, normal to the line between them, has
// the triangle behind it (it is convex), and the particle reaches that plane only within its support value. Exact
// where it is positive; 0 when unsure (centre on the triangle, degenerate triangle). Costs a closest-point test, and a
// support value when that point is within `boundingRadius` (of a sphere about the centre that encloses the shape), a
// small part of superellipsoidTriangle's edge searches.
double triangleClearance(const ShapeParams& s, double boundingRadius, const Pose& p, const Vec3& v0, const Vec3& v1, const Vec3& v2);

// The farthest a point within `boundingRadius` of a body's centre can still move before a collider runs again [m],
// a collider that keeps every centre within `sweepLength` of its bound's reference along each axis and every
// orientation within `rotationMargin` [rad] of its bound's: the body is `displaced` [m] from that reference and
// `turned` [rad] from that orientation now, so it may move by displaced + sqrt(3) sweepLength and turn by turned +
// rotationMargin (a chord of 2 R sin(angle / 2)). A pair whose clearance exceeds it stays apart until that run.
double strideTravel(double displaced, double sweepLength, double turned, double rotationMargin, double boundingRadius);

// A super-ellipsoid (body 2) against a solid box (body 1) with given centre, orientation and half-extents, from the box
// point deepest in the particle as for a triangle: a face contact is exactly the plane contact of that face; at edges
// and corners point1 = that box point, normal = the particle's level-set normal there (from the box towards the
// particle), and no contact across the gap beyond them. Particle centre inside the box: the least-penetrated face's plane.
ContactPoint superellipsoidBox(const ShapeParams& s, const Pose& p, const Vec3& boxCentre, const Quat& boxOrientation, const Vec3& boxHalfExtents);

} // namespace sqmath
