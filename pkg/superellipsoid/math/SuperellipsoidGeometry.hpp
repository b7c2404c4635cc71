// Geometry of one super-ellipsoid in its local frame (Barr's inside-outside function).
// Needs only Eigen: compiled and unit-tested without YADE.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>

namespace sqmath {

using Vec2  = Eigen::Vector2d;
using Vec3  = Eigen::Vector3d;
using Mat2  = Eigen::Matrix2d;
using Mat3  = Eigen::Matrix3d;
using Mat32 = Eigen::Matrix<double, 3, 2>;
using Quat  = Eigen::Quaterniond;

// Supported shape indices: 2 (ellipsoid) to 10 (near-box). Below 1 the shape is non-convex;
// in [1, 2) the surface has edges where the curvature is unbounded, which the Newton contact solver cannot handle.
constexpr double minShapeIndex = 2.0;
constexpr double maxShapeIndex = 10.0;

// F(x,y,z) = (|x/a|^s2 + |y/b|^s2)^(s1/s2) + |z/c|^s1 - 1 ; a,b,c = halfLengths, s1 = "north-south", s2 = "east-west" index.
// A poly-super-ellipsoid (Zhao & Zhao 2019) is eight such octant pieces sharing the indices, each with the half-lengths
// of its side of each axis: continuous and convex. Every function takes points in the body frame, whose origin is the
// centre of mass; the pieces meet at octantOrigin there. Build one with polySuperellipsoid.
struct ShapeParams {
	Vec3   halfLengths { 1, 1, 1 }; // along +x, +y, +z
	double s1 { 2 };
	double s2 { 2 };
	Vec3   negativeHalfLengths { 0, 0, 0 }; // along -x, -y, -z (all 0: ordinary); a zero component: the positive side's
	Vec3   octantOrigin { 0, 0, 0 };        // where the pieces meet (body frame); not used while negativeHalfLengths is zero
};

// Whether the shape is an ordinary super-ellipsoid: negativeHalfLengths left +0. Its functions then run as they did
// before poly-super-ellipsoids, at the cost of this test, made on every evaluation: one branch on the bit patterns (a
// -0 counts as poly, with the same results).
inline bool isOrdinary(const ShapeParams& p)
{
	std::uint64_t x, y, z;
	std::memcpy(&x, &p.negativeHalfLengths[0], sizeof x);
	std::memcpy(&y, &p.negativeHalfLengths[1], sizeof y);
	std::memcpy(&z, &p.negativeHalfLengths[2], sizeof z);
	return (x | y | z) == 0;
}

// The poly-super-ellipsoid with these half-lengths along the positive and the negative axes, its octant origin set so that
// the centre of mass is the body frame's origin. The inputs are to be valid (validationError).
ShapeParams polySuperellipsoid(const Vec3& halfLengths, const Vec3& negativeHalfLengths, double s1, double s2);

// Half-lengths along -x, -y, -z (the zero components of negativeHalfLengths resolved).
inline Vec3 negativeSideHalfLengths(const ShapeParams& p) { return (p.negativeHalfLengths.array() > 0).select(p.negativeHalfLengths, p.halfLengths); }

// Half-lengths of the octant on the sides given by the signs of v's components (the positive side for a zero one).
// The inline functions below test isOrdinary and leave the rest out of line, which keeps the callers' common paths lean.
Vec3        polyOctantHalfLengths(const ShapeParams& p, const Vec3& v);
inline Vec3 octantHalfLengths(const ShapeParams& p, const Vec3& v) { return isOrdinary(p) ? p.halfLengths : polyOctantHalfLengths(p, v); }

// Smallest and largest of the six half-lengths.
double        polySmallestHalfLength(const ShapeParams& p);
inline double smallestHalfLength(const ShapeParams& p) { return isOrdinary(p) ? p.halfLengths.minCoeff() : polySmallestHalfLength(p); }
inline double largestHalfLength(const ShapeParams& p) { return std::max(p.halfLengths.maxCoeff(), p.negativeHalfLengths.maxCoeff()); } // a 0 never wins

// Whether the shape is an ellipsoid (both indices 2), whose functions have closed forms.
inline bool isEllipsoid(const ShapeParams& p) { return p.s1 == 2 && p.s2 == 2; }

// Whether the pieces are mirror images of each other about the body's coordinate planes (the centre of mass at the origin).
inline bool isMirrorSymmetric(const ShapeParams& p) { return isOrdinary(p) || (negativeSideHalfLengths(p) == p.halfLengths && p.octantOrigin == Vec3::Zero()); }

// Whether the pieces meet off the body's origin (never for an ordinary super-ellipsoid, whose octantOrigin is not used).
inline bool hasOctantOffset(const ShapeParams& p) { return !isOrdinary(p) && !(p.octantOrigin == Vec3::Zero()); }

// Empty string when the parameters are valid, otherwise a message saying what is wrong and the allowed range.
std::string validationError(const Vec3& halfLengths, double s1, double s2);
// The same for a poly-super-ellipsoid's six half-lengths (along +x, +y, +z and along -x, -y, -z).
std::string validationError(const Vec3& halfLengths, const Vec3& negativeHalfLengths, double s1, double s2);

// Barr's inside-outside function F (negative inside, 0 on the surface) and its gradient, at a local point.
double insideOutside(const ShapeParams& p, const Vec3& x);
Vec3   insideOutsideGradient(const ShapeParams& p, const Vec3& x);
// Outward unit normal of the level set of F through x (x != octantOrigin).
Vec3 outwardNormal(const ShapeParams& p, const Vec3& x);

// Scaled potential psi = G^2 - 1 with the gauge G = (F + 1)^(1/s1), homogeneous of degree 1 in x - octantOrigin.
// psi has the same zero set as F, is exactly quadratic for ellipsoids and stays well conditioned for any size and index:
// the Newton contact solver works on it. Gradient and Hessian are analytic. Value and gradient are continuous across the
// octants' coordinate planes; the Hessian jumps there where an index is 2 and the half-lengths of the two sides differ.
struct Potential {
	double value;
	Vec3   gradient;
	Mat3   hessian;
};
double    gauge(const ShapeParams& p, const Vec3& x);
Potential scaledPotential(const ShapeParams& p, const Vec3& x);

// Point on the surface whose outward normal is along dir (dir need not be unit): maximises dir . x over the shape. Closed form.
Vec3 supportPoint(const ShapeParams& p, const Vec3& dir);

// Volume (m^3), centre of mass (body frame: zero for a shape from polySuperellipsoid), inertia tensor about the centre of
// mass in the body axes for a given density (kg/m^3 -> kg m^2). Closed forms with Beta functions, octant by octant.
// The products of inertia vanish when at most one axis is asymmetric (half-lengths differing on its two sides).
double volume(const ShapeParams& p);
Vec3   centroid(const ShapeParams& p);
Mat3   inertiaTensor(const ShapeParams& p, double density);

// Principal moments and axes of the inertia tensor: tensor = axes diag(moments) axes^T with axes a rotation (body ->
// principal frame columns). Without products of inertia: the moments about the body axes, in their order, axes = I.
struct PrincipalInertia {
	Vec3 moments;
	Mat3 axes;
};
PrincipalInertia principalInertiaAxes(const ShapeParams& p, double density);
Vec3             principalInertia(const ShapeParams& p, double density); // principalInertiaAxes(p, density).moments

// Radius of the smallest sphere about the centre of mass enclosing the shape (never smaller than the true value).
double boundingRadius(const ShapeParams& p);

// Half-extents along the global axes of the shape rotated by `orientation` (local -> global), from the support function:
// exact for a mirror-symmetric shape, the larger of the two sides' extents otherwise (supportValues with -I gives the
// lower sides).
Vec3 aabbHalfExtents(const ShapeParams& p, const Quat& orientation);

// Support value h(dir) = max of dir . x over the shape (local frame, dir of any length): the extent along a unit dir.
double supportValue(const ShapeParams& p, const Vec3& dir);
// Half the shape's width along dir: (h(dir) + h(-dir)) / 2, h(dir) for a mirror-symmetric shape.
double        polyHalfWidth(const ShapeParams& p, const Vec3& dir);
inline double halfWidth(const ShapeParams& p, const Vec3& dir) { return isOrdinary(p) ? supportValue(p, dir) : polyHalfWidth(p, dir); }

// Support values h(d_k) = max of d_k . x over the shape rotated by `orientation`, for the rows d_k of `directions` (global,
// any length). The rows of a sheared periodic cell's inverse shear give the half-extents in the cell's own frame (of a
// poly-super-ellipsoid the upper ones; the negated rows give the lower).
Vec3 supportValues(const ShapeParams& p, const Quat& orientation, const Mat3& directions);

// Curvature (shape operator, 1/m) of the surface at the surface point on the ray from octantOrigin through x (x not
// octantOrigin; x itself when on the surface) seen along the two local unit `directions`:
// D^T K D with K the curvature tensor, symmetric, acting on the tangent plane at x (the directions are projected on it).
// For orthonormal tangent directions at x its eigenvalues are the principal curvatures; t^T K t the normal curvature.
Mat2 curvatureAlong(const ShapeParams& p, const Vec3& x, const Mat32& directions);

// Surface point at parametric angles (eta in [-pi/2, pi/2], omega in [-pi, pi]), for meshing/export; the octant's
// half-lengths by the signs of the cosines and sines.
Vec3 surfacePoint(const ShapeParams& p, double eta, double omega);

} // namespace sqmath
