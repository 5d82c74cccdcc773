// Mass properties of the solid bounded by an SH surface, by quadrature over directions. In
// spherical coordinates about the centre,
//   V = ∫ r³/3 dΩ,  ∫x dV = ∫ r⁴/4 u dΩ,  ∫x xᵀ dV = ∫ r⁵/5 u uᵀ dΩ.
// For a surface of degree L the integrands are band-limited (degree ≤ 5L + 2 in u), and a
// product rule of Gauss–Legendre in cos θ with ⌈(5L+3)/2⌉ nodes times the trapezoid rule in φ
// with 5L + 3 nodes integrates them exactly: the result is exact up to rounding, the reference
// the sampled estimates and clumps are measured against.
#pragma once

#include "engine/geometry/mass_properties.h"
#include "engine/shape/sh_surface.h"

namespace graindem {

MassProperties ShMassProperties(const ShSurface& surface);

// Surface area ∫ r √(r² + |∇_s r|²) dΩ. This integrand is not band-limited, so the rule is
// refined (`refinement` × the exact-volume rule) until converged; the default gives ~1e-8
// relative error for degree-15 sand particles.
double ShSurfaceArea(const ShSurface& surface, int refinement = 3);

}  // namespace graindem
