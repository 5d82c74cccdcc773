#include "engine/geometry/mass_properties.h"

#include <Eigen/Eigenvalues>

namespace graindem {

MassProperties MassPropertiesFromMoments(const VolumeMoments& moments) {
  MassProperties out;
  out.volume = moments.volume;
  if (moments.volume == 0.0) return out;
  out.centroid = moments.first / moments.volume;
  const Mat3 central = moments.second - moments.volume * out.centroid * out.centroid.transpose();
  out.inertia = central.trace() * Mat3::Identity() - central;
  out.inertia = 0.5 * (out.inertia + out.inertia.transpose()).eval();
  return out;
}

PrincipalFrame ComputePrincipalFrame(const Mat3& inertia) {
  // Self-adjoint solver: eigenvalues come sorted ascending, eigenvectors orthonormal.
  Eigen::SelfAdjointEigenSolver<Mat3> solver(0.5 * (inertia + inertia.transpose()));
  PrincipalFrame frame;
  frame.moments = solver.eigenvalues();
  frame.axes = solver.eigenvectors();
  // Make each axis point into the positive half-space of its largest component so the frame is
  // reproducible, then make it right-handed.
  for (int k = 0; k < 3; ++k) {
    Eigen::Index largest = 0;
    frame.axes.col(k).cwiseAbs().maxCoeff(&largest);
    if (frame.axes(largest, k) < 0) frame.axes.col(k) *= -1.0;
  }
  if (frame.axes.determinant() < 0) frame.axes.col(2) *= -1.0;
  return frame;
}

}  // namespace graindem
