// Each voxel filter against small volumes whose answers are worked out by hand (or, for the
// distance transform, by the definition evaluated by brute force).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/imaging/ct_pipeline.h"
#include "engine/imaging/filters.h"

namespace graindem::imaging {
namespace {

Grid Cube(std::int64_t n) { return Grid{n, n, n, 1e-5}; }

TEST(MedianFilter, BoxMedianInsideAndClippedAtTheBorder) {
  // 3³ volume holding its own index 0…26: the full box of the centre holds all 27 values,
  // median 13; the corner's clipped box holds indices {0,1,3,4,9,10,12,13}, whose upper
  // median (element 4 of 8 sorted) is 9.
  GreyVolume v(Cube(3), 0);
  for (std::size_t i = 0; i < v.data.size(); ++i) v.data[i] = static_cast<std::uint16_t>(i);
  const GreyVolume m = MedianFilter(v, 1);
  EXPECT_EQ(m(1, 1, 1), 13);
  EXPECT_EQ(m(0, 0, 0), 9);
  // Opposite corner: indices {13,14,16,17,22,23,25,26} → element 4 is 22.
  EXPECT_EQ(m(2, 2, 2), 22);
}

TEST(MedianFilter, RemovesIsolatedSpikesAndKeepsEdges) {
  GreyVolume v(Cube(7), 100);
  v(3, 3, 3) = 5000;  // a single hot voxel
  for (std::int64_t z = 0; z < 7; ++z)
    for (std::int64_t y = 0; y < 7; ++y)
      for (std::int64_t x = 5; x < 7; ++x) v(x, y, z) = 900;  // a straight edge at x = 4.5
  const GreyVolume m = MedianFilter(v, 1);
  EXPECT_EQ(m(3, 3, 3), 100);
  for (std::int64_t x = 0; x < 7; ++x) EXPECT_EQ(m(x, 2, 2), x < 5 ? 100 : 900) << x;
  EXPECT_EQ(MedianFilter(v, 0).data, v.data);
}

TEST(Otsu, HandComputedLevel) {
  // Histogram 1:4, 2:2, 5:2, 6:4. Between-class variance w0·w1·(μ0 − μ1)²:
  // t = 2: 4·8·3.75² = 450;  t = 3…5: 6·6·(17/3 − 4/3)² = 676;  t = 6: 8·4·3.75² = 450.
  // The first maximum is t = 3 (classes {1, 2} and {5, 6}).
  GreyVolume v(Grid{12, 1, 1, 1e-5}, 0);
  const std::uint16_t values[12] = {1, 1, 1, 1, 2, 2, 5, 5, 6, 6, 6, 6};
  std::copy(values, values + 12, v.data.begin());
  auto level = OtsuLevel(v);
  ASSERT_TRUE(level.ok());
  EXPECT_EQ(level.value(), 3);
  const MaskVolume mask = Threshold(v, level.value());
  EXPECT_EQ(std::count(mask.data.begin(), mask.data.end(), 1), 6);
  EXPECT_EQ(mask.data[5], 0);
  EXPECT_EQ(mask.data[6], 1);
}

TEST(Otsu, SingleValueIsAnError) {
  GreyVolume v(Cube(4), 7);
  auto level = OtsuLevel(v);
  ASSERT_FALSE(level.ok());
  EXPECT_EQ(level.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(level.status().message().find("single grey value (7)"), std::string::npos);
}

TEST(FillCavities, FillsEnclosedPoresOnly) {
  // A 5³ shell one voxel thick (voxels 1…5) around a 3³ pore, in a 7³ volume.
  MaskVolume m(Cube(7), 0);
  for (std::int64_t z = 1; z <= 5; ++z)
    for (std::int64_t y = 1; y <= 5; ++y)
      for (std::int64_t x = 1; x <= 5; ++x) m(x, y, z) = 1;
  for (std::int64_t z = 2; z <= 4; ++z)
    for (std::int64_t y = 2; y <= 4; ++y)
      for (std::int64_t x = 2; x <= 4; ++x) m(x, y, z) = 0;
  MaskVolume open = m;
  open(1, 3, 3) = 0;  // a hole in the wall connects the pore to the outside
  EXPECT_EQ(FillCavities(m), 27);
  EXPECT_EQ(std::count(m.data.begin(), m.data.end(), 1), 125);
  EXPECT_EQ(FillCavities(open), 0);
}

TEST(LabelComponents, ConnectivityAndRasterOrder) {
  MaskVolume m(Grid{6, 4, 3, 1e-5}, 0);
  m(4, 0, 0) = 1;  // first in raster order → label 1
  m(1, 1, 1) = 1;
  m(2, 2, 2) = 1;  // touches (1,1,1) only at a corner
  m(0, 3, 0) = 1;  // alone; first voxel at z = 0, after (4,0,0)
  LabelVolume labels;
  EXPECT_EQ(LabelComponents(m, Connectivity::kFull26, labels), 3);
  EXPECT_EQ(labels(4, 0, 0), 1);
  EXPECT_EQ(labels(0, 3, 0), 2);
  EXPECT_EQ(labels(1, 1, 1), 3);
  EXPECT_EQ(labels(2, 2, 2), 3);
  EXPECT_EQ(LabelComponents(m, Connectivity::kFaces6, labels), 4);
  EXPECT_NE(labels(1, 1, 1), labels(2, 2, 2));
}

TEST(LabelComponents, UShapeMergesLabelsMetApart) {
  // A U: two arms that start apart in raster order and join at the bottom row (y = 2).
  MaskVolume m(Grid{5, 3, 1, 1e-5}, 0);
  for (std::int64_t y = 0; y < 3; ++y) m(0, y, 0) = m(4, y, 0) = 1;
  for (std::int64_t x = 0; x < 5; ++x) m(x, 2, 0) = 1;
  LabelVolume labels;
  EXPECT_EQ(LabelComponents(m, Connectivity::kFaces6, labels), 1);
  EXPECT_EQ(labels(4, 0, 0), 1);
}

TEST(DistanceTransform, HandValuesAndNoBackground) {
  // One background voxel at the centre of a 5³ solid: the corner is (2, 2, 2) away, d² = 12;
  // a face neighbour 1; the background itself 0.
  MaskVolume m(Cube(5), 1);
  m(2, 2, 2) = 0;
  const auto d = SquaredDistanceTransform(m);
  EXPECT_EQ(d(0, 0, 0), 12u);
  EXPECT_EQ(d(4, 0, 2), 8u);
  EXPECT_EQ(d(2, 3, 2), 1u);
  EXPECT_EQ(d(2, 2, 2), 0u);
  const auto none = SquaredDistanceTransform(MaskVolume(Cube(3), 1));
  EXPECT_EQ(none(1, 1, 1), kNoBackground);
}

TEST(DistanceTransform, ExactAgainstBruteForce) {
  const Grid g{9, 7, 6, 1e-5};
  MaskVolume m(g, 0);
  std::mt19937 rng(3);
  for (auto& v : m.data) v = (rng() % 10) < 8 ? 1 : 0;  // 20% background
  const auto d = SquaredDistanceTransform(m);
  for (std::int64_t z = 0; z < g.nz; ++z)
    for (std::int64_t y = 0; y < g.ny; ++y)
      for (std::int64_t x = 0; x < g.nx; ++x) {
        std::int64_t best = std::numeric_limits<std::int64_t>::max();
        for (std::int64_t c = 0; c < g.nz; ++c)
          for (std::int64_t b = 0; b < g.ny; ++b)
            for (std::int64_t a = 0; a < g.nx; ++a)
              if (!m(a, b, c)) best = std::min(best, (a - x) * (a - x) + (b - y) * (b - y) + (c - z) * (c - z));
        ASSERT_EQ(static_cast<std::int64_t>(d(x, y, z)), best) << x << " " << y << " " << z;
      }
}

MaskVolume TwoBalls(const Grid& g, double r, const Vec3& a, const Vec3& b) {
  MaskVolume m(g, 0);
  for (std::int64_t z = 0; z < g.nz; ++z)
    for (std::int64_t y = 0; y < g.ny; ++y)
      for (std::int64_t x = 0; x < g.nx; ++x) {
        const Vec3 p(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z));
        if ((p - a).norm() <= r || (p - b).norm() <= r) m(x, y, z) = 1;
      }
  return m;
}

TEST(Watershed, SplitsTwoTouchingBallsSymmetrically) {
  // Balls of radius 6 voxels, centres 11 apart: the neck radius is √(36 − 30.25) ≈ 2.4, so
  // each peak (≈ 7 from the distance to the outside) stands ≈ 4.5 above the saddle.
  const Grid g{31, 17, 17, 1e-5};
  const MaskVolume m = TwoBalls(g, 6.0, Vec3(10, 8, 8), Vec3(21, 8, 8));
  const auto d = SquaredDistanceTransform(m);
  LabelVolume labels;
  ASSERT_EQ(Watershed(m, d, 2.0, labels), 2);
  EXPECT_EQ(labels(10, 8, 8), 1);
  EXPECT_EQ(labels(21, 8, 8), 2);
  const auto n1 = std::count(labels.data.begin(), labels.data.end(), 1);
  const auto n2 = std::count(labels.data.begin(), labels.data.end(), 2);
  const auto solid = std::count(m.data.begin(), m.data.end(), 1);
  EXPECT_EQ(n1 + n2, solid);  // every solid voxel is assigned
  EXPECT_LE(std::abs(n1 - n2), solid / 50);
  // The cut runs through the neck (x = 15.5): voxels with x ≤ 13 are in ball 1, x ≥ 18 in ball 2.
  for (std::int64_t z = 0; z < g.nz; ++z)
    for (std::int64_t y = 0; y < g.ny; ++y)
      for (std::int64_t x = 0; x < g.nx; ++x) {
        if (!m(x, y, z)) continue;
        if (x <= 13) {
          EXPECT_EQ(labels(x, y, z), 1);
        }
        if (x >= 18) {
          EXPECT_EQ(labels(x, y, z), 2);
        }
      }
  // A height guard above the peaks' dynamic keeps them together.
  EXPECT_EQ(Watershed(m, d, 6.0, labels), 1);
}

TEST(Watershed, HMaximaGuardAgainstOverSegmentation) {
  // Balls of radius 6 with centres 4 apart: one peanut-shaped grain whose waist radius is
  // √(36 − 4) ≈ 5.66, so its two distance maxima differ from the saddle by < 1 voxel.
  const Grid g{25, 17, 17, 1e-5};
  const MaskVolume m = TwoBalls(g, 6.0, Vec3(10, 8, 8), Vec3(14, 8, 8));
  const auto d = SquaredDistanceTransform(m);
  LabelVolume labels;
  EXPECT_EQ(Watershed(m, d, 1.0, labels), 1);
  LabelVolume components;
  EXPECT_EQ(LabelComponents(m, Connectivity::kFull26, components), 1);
  EXPECT_EQ(labels.data, components.data);
}

TEST(RemoveBorderAndSmall, CountsAndRenumbers) {
  LabelVolume labels(Grid{10, 10, 10, 1e-5}, 0);
  labels(0, 5, 5) = 1;  // touches the border
  for (std::int64_t x = 2; x < 5; ++x) labels(x, 5, 5) = 2;  // 3 voxels, inside
  for (std::int64_t x = 2; x < 8; ++x)
    for (std::int64_t y = 2; y < 4; ++y) labels(x, y, 5) = 3;  // 12 voxels, inside
  auto stats = ComputeLabelStatistics(labels, 3);
  EXPECT_TRUE(stats[1].touches_border);
  EXPECT_EQ(stats[3].voxels, 12);
  EXPECT_EQ(stats[3].min[0], 2);
  EXPECT_EQ(stats[3].max[1], 3);
  EXPECT_NEAR(stats[2].centroid.x(), 3.5e-5, 1e-15);  // voxel centres 2.5, 3.5, 4.5 × 10 µm
  const RemovalReport r = RemoveBorderAndSmall(labels, stats, 5);
  EXPECT_EQ(r.kept, 1);
  EXPECT_EQ(r.border, 1);
  EXPECT_EQ(r.too_small, 1);
  EXPECT_EQ(labels(0, 5, 5), 0);
  EXPECT_EQ(labels(3, 5, 5), 0);
  EXPECT_EQ(labels(5, 3, 5), 1);
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_EQ(stats[1].voxels, 12);
}

TEST(SurfacePoints, FaceCentresOfAVoxelBlock) {
  // A 2 × 1 × 1 block has 10 exposed faces; the shared face is not a surface.
  LabelVolume labels(Grid{4, 3, 3, 2e-5}, 0);
  labels(1, 1, 1) = labels(2, 1, 1) = 7;
  const std::int64_t lo[3] = {0, 0, 0}, hi[3] = {3, 2, 2};
  const auto points = ParticleSurfacePoints(labels, 7, lo, hi);
  ASSERT_EQ(points.size(), 10u);
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : points) mean += p;
  mean /= 10.0;
  // The block spans x ∈ [20, 60] µm, y, z ∈ [20, 40] µm: centre (40, 30, 30) µm.
  EXPECT_NEAR(mean.x(), 4e-5, 1e-15);
  EXPECT_NEAR(mean.y(), 3e-5, 1e-15);
  const auto x_faces = std::count_if(points.begin(), points.end(),
                                     [](const Vec3& p) { return std::abs(p.x() - 2e-5) < 1e-12 || std::abs(p.x() - 6e-5) < 1e-12; });
  EXPECT_EQ(x_faces, 2);
}

}  // namespace
}  // namespace graindem::imaging
