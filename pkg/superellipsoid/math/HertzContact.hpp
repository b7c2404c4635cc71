// Hertz's elliptical contact between two smooth convex elastic bodies (Johnson, Contact Mechanics, 1985, section 4.2),
// reduced to the two equivalent radii a spherical Hertz-Mindlin law needs, plus a bound that keeps flat faces finite.
// Standard library only: compiled and unit-tested without YADE.
//
// Theory. Near the first contact point the gap between the undeformed surfaces is A x^2 + B y^2 with A = k1/2 <= B = k2/2,
// k1 <= k2 the principal relative curvatures (eigenvalues of the sum of both surfaces' curvature tensors on the tangent
// plane; two spheres: k = 1/R1 + 1/R2). The contact area is an ellipse with semi-axes a >= b (a along the direction of
// k1), e^2 = 1 - b^2/a^2, and with the complete elliptic integrals K(e), E(e), the peak pressure p0 and
// 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2:
//   A = p0 b (K - E) / (E* a^2 e^2),   B = p0 b ((a^2/b^2) E - K) / (E* a^2 e^2),   depth = p0 b K / E*,   F = 2/3 pi a b p0.
// B/A alone fixes e. With D = (K - E)/e^2 (-> pi/4 for a circle) the rest gives two radii that do not depend on depth:
//   forceRadius   = pi^2 D / (2 K^3 k1)   so that F = 4/3 E* sqrt(forceRadius) depth^1.5 exactly,
//   contactRadius = 2 D (b/a) / (K k1)    so that a b = contactRadius depth (the mean semi-axis sqrt(a b) sets the
//                                         tangential stiffness 8 G* sqrt(a b) and the rolling resistance).
// For a circle (k1 = k2 = k) both are 1/k, the spherical Hertz law. They differ from the geometric mean
// R* = 1/sqrt(k1 k2) as the contact gets elongated: the force is 4.0 % higher than with R* at B/A = 4 (a prolate of
// aspect 2 lying on its side on a flat), 21.2 % at B/A = 25 (aspect 5).
//
// Flat faces. Blocky super-ellipsoids have zero curvature at face centres, where Hertz's contact (and both radii) grow
// without bound. Rule: the contact cannot be wider than the bodies. Along principal direction i the Hertz semi-axis,
// sqrt(depth/k_i) in the circular limit, may not exceed width_i, the half-width of the smaller body's cross-section
// in that direction (given by the caller). This is applied before the elliptical solution as a lower bound on each
// relative curvature:
//   k_i <- max(k_i, depth / width_i^2).
// Curved surfaces (k_i >> depth/width_i^2) are untouched. Two flat faces get k_i = depth/width_i^2, so both radii scale
// as width^2/depth, the mean semi-axis sqrt(a b) stays at ~ the widths and the force is linear in depth, the scaling
// of a flat punch: for width1 = width2 = w, F = 4/3 E* w depth, 2/3 of a rigid circular punch's 2 E* w depth (the bound
// fixes the size of the contact, not the punch's singular pressure profile). The bound is continuous where it
// switches on, and the radii never increase with either curvature.
//
// Accuracy. The dependence on B/A is a table of degree-7 polynomials in ln(B/A) (56 pieces of width 0.5, continuous at
// the joints) fitted to the exact solution (K and E by the arithmetic-geometric mean) when first used (~2 ms): relative
// error < 1e-11 (2.3e-12 at worst against an independent quadrature, B/A from 1 to 1e12). The circle (B/A = 1) is exact
// to rounding. Cost ~25-35 ns per call.
//
// The local exponent of the force law, d ln F / d ln depth = 1.5 + 1/2 d ln forceRadius / d ln depth, is exact (the
// table's derivative): a curvature raised by the bound grows in proportion to depth, the others are fixed.
//
// Degenerate input is clamped, never NaN (all outputs finite, radii >= 0):
// - a NaN or negative curvature counts as 0 (flat), +inf as the largest double; a NaN or negative depth as 0;
// - the bound uses width_i^2: +inf or NaN disables it (the caller passes +inf when it knows the bound cannot act);
// - B/A is capped at 1e12 (an ellipse thinner than b/a = 2.5e-7, a line contact): k1 is raised to 1e-12 k2;
// - no curvature scale at all (k1 = k2 = 0 after the bound: zero depth, or flat faces with no finite width) gives
//   radii 0 and axisRatio 1, i.e. no force. Callers with flat faces must pass finite widths.
#pragma once

namespace sqmath {

struct HertzRadii {
	double forceRadius;              // [m]: F = 4/3 E* sqrt(forceRadius) depth^1.5
	double contactRadius;            // [m]: contact semi-axes a b = contactRadius depth
	double axisRatio;                // b/a of the contact ellipse, in (0, 1]; the major axis a lies along the smaller curvature
	bool   dependsOnDepth { false }; // the flat-face bound raised a curvature: the radii change with depth
	double forceExponent { 1.5 };    // d ln F / d ln depth of F = 4/3 E* sqrt(forceRadius(depth)) depth^1.5 [-]: 1.5 on curved
	                                 // surfaces, 1 between flat faces (both curvatures bounded), in between when one is
};

// k1, k2: principal relative curvatures [1/m], in any order; width1, width2: half-widths [m] bounding the contact
// along the corresponding principal directions (flat-face rule above); depth: overlap [m].
HertzRadii ellipticalHertz(double k1, double k2, double depth, double width1, double width2);

} // namespace sqmath
