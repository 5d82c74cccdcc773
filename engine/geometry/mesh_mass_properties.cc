#include "engine/geometry/mesh_mass_properties.h"

namespace graindem {

VolumeMoments TetrahedronMoments(const Vec3& v0, const Vec3& v1, const Vec3& v2,
                                 const Vec3& v3) {
  VolumeMoments m;
  m.volume = (v1 - v0).dot((v2 - v0).cross(v3 - v0)) / 6.0;
  const Vec3 sum = v0 + v1 + v2 + v3;
  m.first = m.volume * sum / 4.0;
  m.second = m.volume / 20.0 *
             (v0 * v0.transpose() + v1 * v1.transpose() + v2 * v2.transpose() +
              v3 * v3.transpose() + sum * sum.transpose());
  return m;
}

MassProperties MeshMassProperties(const TriangleMesh& mesh) {
  Vec3 reference = Vec3::Zero();
  for (const Vec3& v : mesh.vertices) reference += v;
  if (!mesh.vertices.empty()) reference /= static_cast<double>(mesh.vertices.size());
  // Integrate in coordinates relative to the reference point, then shift back.
  VolumeMoments total;
  for (const auto& t : mesh.triangles) {
    total += TetrahedronMoments(Vec3::Zero(), mesh.vertices[t[0]] - reference,
                                mesh.vertices[t[1]] - reference,
                                mesh.vertices[t[2]] - reference);
  }
  MassProperties out = MassPropertiesFromMoments(total);
  out.centroid += reference;
  return out;
}

}  // namespace graindem
