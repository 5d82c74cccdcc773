// The only place where graindem.v1.Scene (proto / JSON) becomes the engine's SceneDescription.
// Used by the server's jobs and by the client's `run --local`, so both run identical scenes.
#pragma once

#include <string>

#include "engine/core/status.h"
#include "engine/scenes/scene.h"
#include "graindem/v1/scene.pb.h"

namespace graindem::jobs {

// Largest lists a scene may hold, checked before anything is built from them (docs/service.md,
// "Limits"). Bodies, clumps and their member spheres are bounded by the server's --max-bodies
// and --max-spheres (server/job_validation.h).
inline constexpr int kMaxMaterials = 256;
inline constexpr int kMaxClumpTypes = 4096;
inline constexpr int kMaxMembersPerClumpType = 10000;
inline constexpr int kMaxWalls = 1024;

// Parses JSON (protobuf JSON mapping; unknown fields are an error) into the message.
StatusOr<v1::Scene> ParseSceneJson(const std::string& json);
// Converts and validates; errors name the field and its allowed range.
StatusOr<SceneDescription> SceneFromProto(const v1::Scene& scene);
// Reads a scene file: ParseSceneJson + SceneFromProto, errors prefixed with the path.
StatusOr<SceneDescription> LoadSceneFile(const std::string& path, std::string* json_out = nullptr);

}  // namespace graindem::jobs
