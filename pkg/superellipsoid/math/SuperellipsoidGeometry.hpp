// Geometry of one super-ellipsoid in its local frame (Barr's inside-outside function).
// Needs only Eigen: compiled and unit-tested without YADE.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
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
struct ShapeParams {
	Vec3   halfLengths { 1, 1, 1 };
	double s1 { 2 };
	double s2 { 2 };
};

// Empty string when the parameters are valid, otherwise a message saying what is wrong and the allowed range.
std::string validationError(const Vec3& halfLengths, double s1, double s2);

// Barr's inside-outside function F (negative inside, 0 on the surface) and its gradient, at a local point.
double insideOutside(const ShapeParams& p, const Vec3& x);
Vec3   insideOutsideGradient(const ShapeParams& p, const Vec3& x);
// Outward unit normal of the level set of F through x (x != 0).
Vec3 outwardNormal(const ShapeParams& p, const Vec3& x);

// Scaled potential psi = G^2 - 1 with the gauge G = (F + 1)^(1/s1), homogeneous of degree 1 in x.
// psi has the same zero set as F, is exactly quadratic for ellipsoids and stays well conditioned for any size and index:
// the Newton contact solver works on it. Gradient and Hessian are analytic.
struct Potential {
	double value;
	Vec3   gradient;
	Mat3   hessian;
};
double    gauge(const ShapeParams& p, const Vec3& x);
Potential scaledPotential(const ShapeParams& p, const Vec3& x);

// Point on the surface whose outward normal is along dir (dir need not be unit): maximises dir . x over the shape. Closed form.
Vec3 supportPoint(const ShapeParams& p, const Vec3& dir);

// Volume (m^3) and principal moments of inertia about the local axes through the centre, for a given density
// (kg/m^3 -> kg m^2). Closed forms with Beta functions.
double volume(const ShapeParams& p);
Vec3   principalInertia(const ShapeParams& p, double density);

// Radius of the smallest centred sphere enclosing the shape (never smaller than the true value).
double boundingRadius(const ShapeParams& p);

// Half-extents along the global axes of the shape rotated by `orientation` (local -> global): exact, from the support function.
Vec3 aabbHalfExtents(const ShapeParams& p, const Quat& orientation);

// Support value h(dir) = max of dir . x over the shape (local frame, dir of any length): the extent along a unit dir.
double supportValue(const ShapeParams& p, const Vec3& dir);

// Support values h(d_k) = max of d_k . x over the shape rotated by `orientation`, for the rows d_k of `directions` (global,
// any length). The rows of a sheared periodic cell's inverse shear give the half-extents in the cell's own frame.
Vec3 supportValues(const ShapeParams& p, const Quat& orientation, const Mat3& directions);

// Curvature (shape operator, 1/m) of the surface at the surface point on the ray from the centre through x (x != 0; x
// itself when on the surface) seen along the two local unit `directions`:
// D^T K D with K the curvature tensor, symmetric, acting on the tangent plane at x (the directions are projected on it).
// For orthonormal tangent directions at x its eigenvalues are the principal curvatures; t^T K t the normal curvature.
Mat2 curvatureAlong(const ShapeParams& p, const Vec3& x, const Mat32& directions);

// Surface point at parametric angles (eta in [-pi/2, pi/2], omega in [-pi, pi]), for meshing/export.
Vec3 surfacePoint(const ShapeParams& p, double eta, double omega);

} // namespace sqmath
