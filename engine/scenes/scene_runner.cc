#include "engine/scenes/scene_runner.h"

namespace graindem {

RunFileMetadata RunMetadataFor(const SceneDescription& scene, const TimeStepChoice& dt,
                               const std::string& scene_json) {
  RunFileMetadata meta;
  meta.scene_json = scene_json;
  meta.rayleigh_time = dt.rayleigh_time;
  meta.rayleigh_fraction = dt.fraction;
  meta.time_step_rule = dt.Describe();
  meta.body_clump_type.assign(scene.spheres.size(), -1);
  for (const ClumpSpec& c : scene.clumps) meta.body_clump_type.push_back(c.type);
  for (const ClumpType& t : scene.clump_types) meta.clump_type_names.push_back(t.name);
  return meta;
}

}  // namespace graindem
