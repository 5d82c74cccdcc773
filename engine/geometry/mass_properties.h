// Volume, centre of mass and inertia of a homogeneous body, and its principal frame.
// Inertia is stored per unit density (∫ (|r|² 1 − r rᵀ) dV about the centroid, in m⁵): a body
// of density ρ has mass ρ·volume and inertia tensor ρ·inertia.
#pragma once

#include "engine/geometry/vec.h"

namespace graindem {

struct MassProperties {
  double volume = 0.0;               // [m³]
  Vec3 centroid = Vec3::Zero();      // [m]
  Mat3 inertia = Mat3::Zero();       // about the centroid, per unit density [m⁵]
};

// Integrals of 1, x and x xᵀ over a volume, about the origin. Sums of these are exact for
// unions of disjoint pieces, which is how tetrahedra, quadrature cells and sample points add up.
struct VolumeMoments {
  double volume = 0.0;            // ∫ dV
  Vec3 first = Vec3::Zero();      // ∫ x dV
  Mat3 second = Mat3::Zero();     // ∫ x xᵀ dV

  VolumeMoments& operator+=(const VolumeMoments& o) {
    volume += o.volume;
    first += o.first;
    second += o.second;
    return *this;
  }
};

// Centroid c = first/volume; inertia about c from the parallel-axis theorem:
// C = second − V c cᵀ, I = tr(C)·1 − C.
MassProperties MassPropertiesFromMoments(const VolumeMoments& moments);

// Principal moments in ascending order and the matching axes as the columns of a proper
// rotation (det = +1): inertia = axes · diag(moments) · axesᵀ.
struct PrincipalFrame {
  Vec3 moments = Vec3::Zero();  // [m⁵] per unit density
  Mat3 axes = Mat3::Identity();
};

PrincipalFrame ComputePrincipalFrame(const Mat3& inertia);

}  // namespace graindem
