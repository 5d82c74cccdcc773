// NIST/VCCTL coefficient files: the complex → real conversion against a direct evaluation of
// the complex series, round trips, recovery of the coefficients by a fit of points on the
// particle's own surface, and every malformed-file error.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "engine/shape/nist_sh_file.h"
#include "engine/shape/sh_fit.h"
#include "engine/shape/sh_mass_properties.h"
#include "tests/shape/test_util.h"

namespace graindem {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The complex series of the VCCTL code evaluated directly (its harm()):
// Y_nm = (−1)^m √((2n+1)/4π (n−m)!/(n+m)!) P_n^m(cos θ) e^{imφ}, Y_n,−m = (−1)^m conj(Y_nm),
// with std::assoc_legendre, which carries no (−1)^m of its own.
double ComplexSeriesRadius(const std::string& text, double theta, double phi) {
  std::istringstream in(text);
  int n = 0, m = 0;
  double re = 0, im = 0;
  std::complex<double> r = 0;
  while (in >> n >> m >> re >> im) {
    const int am = std::abs(m);
    const double k = std::sqrt((2 * n + 1) / (4 * std::numbers::pi) * std::tgamma(n - am + 1) /
                               std::tgamma(n + am + 1));
    std::complex<double> y = ((am % 2) ? -1.0 : 1.0) * k *
                             std::assoc_legendre(static_cast<unsigned>(n), static_cast<unsigned>(am), std::cos(theta)) *
                             std::polar(1.0, am * phi);
    if (m < 0) y = ((am % 2) ? -1.0 : 1.0) * std::conj(y);
    r += std::complex<double>(re, im) * y;
  }
  EXPECT_LT(std::abs(r.imag()), 1e-9) << "the series must be real";
  return r.real();
}

TEST(NistShFile, RealBasisReproducesTheComplexSeries) {
  const std::string path = testing::NistFile("00003");
  NistShReadOptions options;
  options.metres_per_unit = 1.0;
  const auto surface = ReadNistShFile(path, options);
  ASSERT_TRUE(surface.ok()) << surface.status().message();
  EXPECT_EQ(surface->degree(), 15);
  const std::string text = ReadText(path);
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    const double theta = std::acos(2 * u(random) - 1), phi = 2 * std::numbers::pi * u(random);
    const double expected = ComplexSeriesRadius(text, theta, phi);
    EXPECT_NEAR(surface->Radius(sh::DirectionFromAngles(theta, phi)), expected, 1e-12 * expected);
  }
}

TEST(NistShFile, LengthUnitScalesTheSurface) {
  const auto mm = ReadNistShFile(testing::NistFile("00008"));
  NistShReadOptions unit;
  unit.metres_per_unit = 1.0;
  const auto raw = ReadNistShFile(testing::NistFile("00008"), unit);
  ASSERT_TRUE(mm.ok() && raw.ok());
  EXPECT_LT((mm->coefficients() - 1e-3 * raw->coefficients()).norm(), 1e-18);
}

TEST(NistShFile, WriteThenReadRoundTrips) {
  const auto surface = ReadNistShFile(testing::NistFile("00009"));
  ASSERT_TRUE(surface.ok());
  const std::string out = ::testing::TempDir() + "/roundtrip-anm.dat";
  ASSERT_TRUE(WriteNistShFile(out, surface.value()).ok());
  EXPECT_EQ(ReadText(out), ReadText(testing::NistFile("00009"))) << "byte-for-byte, same format";
  const auto again = ReadNistShFile(out);
  ASSERT_TRUE(again.ok());
  EXPECT_LT((again->coefficients() - surface->coefficients()).cwiseAbs().maxCoeff(), 1e-16);
}

TEST(NistShFile, LowerDegreeTruncates) {
  NistShReadOptions options;
  options.degree = 6;
  const auto low = ReadNistShFile(testing::NistFile("00010"), options);
  const auto full = ReadNistShFile(testing::NistFile("00010"));
  ASSERT_TRUE(low.ok() && full.ok());
  EXPECT_EQ(low->coefficients().size(), 49);
  EXPECT_EQ((low->coefficients() - full->coefficients().head(49)).norm(), 0.0);
}

TEST(NistShFile, FitOfPointsOnItsOwnSurfaceRecoversTheCoefficients) {
  const auto surface = ReadNistShFile(testing::NistFile("00012"));
  ASSERT_TRUE(surface.ok());
  std::vector<Vec3> points;
  for (const Vec3& u : MakeUnitIcosphere(4).vertices) points.push_back(surface->SurfacePoint(u));
  ShFitOptions options;
  options.center = Vec3::Zero();  // the expansion centre of the file
  const auto fit = FitShSurface(points, options);
  ASSERT_TRUE(fit.ok()) << fit.status().message();
  const Eigen::VectorXd& c = surface->coefficients();
  EXPECT_LT((fit->surface.coefficients() - c).cwiseAbs().maxCoeff(), 1e-10 * c[0]);
  EXPECT_LT(fit->rms_residual, 1e-12 * c[0]);
  // About the points' mean instead (the paper's "particle centre") the expansion differs, but
  // the solid is the same to the truncation error.
  const auto centred = FitShSurface(points);
  ASSERT_TRUE(centred.ok()) << centred.status().message();
  EXPECT_NEAR(ShMassProperties(centred->surface).volume / ShMassProperties(surface.value()).volume, 1.0, 2e-3);
}

StatusOr<ShSurface> Parse(const std::string& text, int degree = 15) {
  NistShReadOptions options;
  options.degree = degree;
  return ParseNistShText(text, "test.dat", options);
}

void ExpectError(const StatusOr<ShSurface>& r, const std::string& fragment) {
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find(fragment), std::string::npos) << r.status().message();
}

TEST(NistShFile, BadFilesGiveClearErrors) {
  const std::string good = ReadText(testing::NistFile("00019"));
  ExpectError(Parse(""), "empty file");
  ExpectError(Parse("\n  \n"), "empty file");

  const auto missing = ReadNistShFile("/nonexistent/particle.dat");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);

  // Degree 2 file, degree 15 requested.
  std::string low;
  std::istringstream in(good);
  for (int i = 0; i < 9; ++i) {
    std::string line;
    std::getline(in, line);
    low += line + "\n";
  }
  ExpectError(Parse(low), "degree mismatch: the file holds degree 2, degree 15 was requested");
  EXPECT_TRUE(Parse(low, 2).ok());

  // NaN coefficient on line 3.
  std::string nan = good;
  const size_t line3 = nan.find("   1   0");
  nan.replace(line3, 8 + 20, "   1   0                 nan");
  ExpectError(Parse(nan), "test.dat:3: coefficient is not finite");

  ExpectError(Parse(good.substr(0, good.find("  15  -3"))), "degree 15 is incomplete");
  ExpectError(Parse("   0   0 1.0 0.0\n   1   0 0.1 0.0\n"), "test.dat:2: found (n=1, m=0) where (n=1, m=1)");
  ExpectError(Parse("   0   0 1.0 0.0 extra\n", 0), "unexpected text");
  ExpectError(Parse("   0   0 abc 0.0\n", 0), "expected the real part");
  // Reality condition broken: a_1,-1 must be −conj(a_11).
  ExpectError(Parse("   0   0 1.0 0.0\n   1   1 0.1 0.2\n   1   0 0.0 0.0\n   1  -1 0.1 0.2\n", 1),
              "violate a_n,-m = (-1)^m conj(a_nm)");
  ExpectError(Parse("   0   0 1.0 0.5\n", 0), "non-zero imaginary part");
}

TEST(NistShFile, ComplexRealConversionIsInvertible) {
  const auto surface = ReadNistShFile(testing::NistFile("00023"));
  ASSERT_TRUE(surface.ok());
  const ComplexShCoefficients c = RealToComplexShCoefficients(surface->coefficients(), 15);
  const auto back = ComplexToRealShCoefficients(c, 15);
  ASSERT_TRUE(back.ok());
  EXPECT_LT((back.value() - surface->coefficients()).cwiseAbs().maxCoeff(), 1e-18);
}

}  // namespace
}  // namespace graindem
