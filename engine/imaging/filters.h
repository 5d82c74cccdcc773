// Voxel filters of the µCT pipeline (paper §2.1): median denoising, thresholding (given level
// or Otsu), cavity filling, connected-component labelling, exact Euclidean distance transform,
// marker-controlled watershed with h-maxima markers, and removal of border-touching and small
// particles. All run on the whole volume with OpenMP where the work is independent per line.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/status.h"
#include "engine/imaging/volume.h"

namespace graindem::imaging {

// Median over the (2r+1)³ box around each voxel (the box of ITK's MedianImageFilter); at the
// volume border the box is clipped to the voxels that exist. radius 0 copies.
GreyVolume MedianFilter(const GreyVolume& in, int radius);

// Otsu's level: the grey value t maximising the between-class variance of the classes
// {v < t} and {v ≥ t} of the histogram. FailedPrecondition if the volume holds one value only.
StatusOr<std::uint16_t> OtsuLevel(const GreyVolume& in);

// 1 where v ≥ level, else 0 (particles are brighter than the pore space).
MaskVolume Threshold(const GreyVolume& in, std::uint16_t level);

// Sets to solid every background region (6-connected) that does not reach the volume border:
// pores enclosed in a grain, which a star-shaped surface cannot represent. Returns how many
// voxels were filled.
std::int64_t FillCavities(MaskVolume& mask);

enum class Connectivity { kFaces6 = 6, kFull26 = 26 };

// Labels the connected components of the solid voxels 1…n in raster order of their first voxel
// (lowest z, then y, then x). Returns n.
int LabelComponents(const MaskVolume& mask, Connectivity connectivity, LabelVolume& labels);

// Exact squared Euclidean distance, in voxels², from each solid voxel centre to the nearest
// background voxel centre (0 on background). Outside the volume counts as solid, so the border
// does not create distance minima. Felzenszwalb & Huttenlocher's separable lower-envelope
// algorithm, O(n) per line. A volume without background gets the value kNoBackground.
inline constexpr std::uint32_t kNoBackground = 0xffffffffu;
Volume<std::uint32_t> SquaredDistanceTransform(const MaskVolume& mask);

// Marker-controlled watershed of the negated distance map restricted to the solid voxels,
// with the h-maxima markers: a regional maximum of the distance map becomes a marker (and a
// particle) only if its dynamic, its height above the highest saddle that joins it to a higher
// maximum, is at least h_voxels. This is the guard against over-segmentation: an elongated or
// rough grain has several distance maxima, but they are joined by ridges that dip less than h.
// Implemented as flooding in decreasing distance with a union–find of basins (26-connected):
// when two basins meet at level d and both peaks exceed d by at least h they stay apart,
// otherwise the lower is merged into the higher; each voxel joins the basin of its neighbour
// of greatest distance (the direction the flood came from).
// This equals flooding from the EMAX_h markers (regional maxima of the h-maxima transform),
// up to the order of voxels of equal distance. Labels 1…n in raster order of their
// first voxel; returns n.
int Watershed(const MaskVolume& mask, const Volume<std::uint32_t>& squared_distance, double h_voxels,
              LabelVolume& labels);

struct LabelStatistics {
  std::int64_t voxels = 0;
  bool touches_border = false;
  std::int64_t min[3] = {0, 0, 0};  // bounding box in voxels, inclusive
  std::int64_t max[3] = {0, 0, 0};
  Vec3 centroid = Vec3::Zero();  // of the voxel centres [m]
};

// Statistics of labels 1…n (index 0 unused).
std::vector<LabelStatistics> ComputeLabelStatistics(const LabelVolume& labels, int n);

struct RemovalReport {
  int kept = 0;
  int border = 0;     // touched a face of the volume
  int too_small = 0;  // fewer than min_voxels (and not at the border)
};

// Removes (sets to 0) labels touching the volume border and labels of fewer than min_voxels
// voxels, then renumbers the rest 1…kept in their previous order. `stats` is updated to match.
RemovalReport RemoveBorderAndSmall(LabelVolume& labels, std::vector<LabelStatistics>& stats,
                                   std::int64_t min_voxels, bool remove_border = true);

}  // namespace graindem::imaging
