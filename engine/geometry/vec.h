// Eigen aliases used throughout the engine. SI units everywhere (m, kg, s, Pa).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graindem {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

}  // namespace graindem
