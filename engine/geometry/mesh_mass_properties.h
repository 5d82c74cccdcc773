// Exact mass properties of the solid bounded by a closed triangle mesh, by the divergence
// theorem: the solid is the signed sum of the tetrahedra (o, a, b, c) spanned by a reference
// point o and each outward-oriented triangle, and each tetrahedron's integrals of 1, x and x xᵀ
// are polynomials of its vertices. Exact up to rounding for any closed, consistently oriented
// mesh (convex or not).
#pragma once

#include "engine/geometry/mass_properties.h"
#include "engine/geometry/triangle_mesh.h"

namespace graindem {

// Integrals over the tetrahedron (v0, v1, v2, v3), signed by its orientation:
//   V = det[v1−v0, v2−v0, v3−v0]/6,  ∫x = V·(Σ v_k)/4,
//   ∫x xᵀ = V/20 · (Σ_k v_k v_kᵀ + (Σ_k v_k)(Σ_k v_k)ᵀ).
VolumeMoments TetrahedronMoments(const Vec3& v0, const Vec3& v1, const Vec3& v2, const Vec3& v3);

// The mesh must be watertight (see DescribeWatertightnessDefect); the result is meaningless
// otherwise. The tetrahedra are taken from the vertex mean, which keeps the sums well
// conditioned for a body far from the origin.
MassProperties MeshMassProperties(const TriangleMesh& mesh);

}  // namespace graindem
