#include "engine/shape/nist_sh_file.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

#include "engine/shape/real_spherical_harmonics.h"

namespace graindem {
namespace {

double Sign(int m) { return (m % 2 == 0) ? 1.0 : -1.0; }

struct Line {
  int n = 0, m = 0;
  double re = 0, im = 0;
};

// Parses `n m Re Im` strictly: four fields, integers then finite reals, nothing after.
bool ParseLine(const std::string& text, Line* out, std::string* why) {
  const char* p = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(p, &end, 10);
  if (end == p) return *why = "expected the degree n", false;
  p = end;
  const long m = std::strtol(p, &end, 10);
  if (end == p) return *why = "expected the order m", false;
  p = end;
  const double re = std::strtod(p, &end);
  if (end == p) return *why = "expected the real part", false;
  p = end;
  const double im = std::strtod(p, &end);
  if (end == p) return *why = "expected the imaginary part", false;
  p = end;
  while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
  if (*p != '\0') return *why = "unexpected text after the four fields", false;
  if (!std::isfinite(re) || !std::isfinite(im)) return *why = "coefficient is not finite", false;
  if (n < 0 || n > 1000 || m < -n || m > n) return *why = "(n, m) out of range", false;
  out->n = static_cast<int>(n);
  out->m = static_cast<int>(m);
  out->re = re;
  out->im = im;
  return true;
}

}  // namespace

StatusOr<Eigen::VectorXd> ComplexToRealShCoefficients(const ComplexShCoefficients& complex,
                                                      int degree, double tolerance) {
  if (static_cast<int>(complex.size()) < sh::CoefficientCount(degree)) {
    return InvalidArgument("degree " + std::to_string(degree) + " needs " +
                           std::to_string(sh::CoefficientCount(degree)) +
                           " complex coefficients, got " + std::to_string(complex.size()));
  }
  double scale = 0.0;
  for (int i = 0; i < sh::CoefficientCount(degree); ++i) scale = std::max(scale, std::abs(complex[i]));
  const double allowed = tolerance * std::max(scale, 1e-300);
  Eigen::VectorXd real(sh::CoefficientCount(degree));
  for (int n = 0; n <= degree; ++n) {
    const std::complex<double> a0 = complex[sh::CoefficientIndex(n, 0)];
    if (std::abs(a0.imag()) > allowed) {
      return InvalidArgument("coefficient (n=" + std::to_string(n) +
                             ", m=0) has a non-zero imaginary part; r(θ, φ) would not be real");
    }
    real[sh::CoefficientIndex(n, 0)] = a0.real();
    for (int m = 1; m <= n; ++m) {
      const std::complex<double> a = complex[sh::CoefficientIndex(n, m)];
      const std::complex<double> a_neg = complex[sh::CoefficientIndex(n, -m)];
      if (std::abs(a_neg - Sign(m) * std::conj(a)) > allowed) {
        return InvalidArgument("coefficients (n=" + std::to_string(n) + ", m=±" +
                               std::to_string(m) +
                               ") violate a_n,-m = (-1)^m conj(a_nm); r(θ, φ) would not be real");
      }
      real[sh::CoefficientIndex(n, m)] = Sign(m) * std::numbers::sqrt2 * a.real();
      real[sh::CoefficientIndex(n, -m)] = -Sign(m) * std::numbers::sqrt2 * a.imag();
    }
  }
  return real;
}

ComplexShCoefficients RealToComplexShCoefficients(const Eigen::VectorXd& real, int degree) {
  ComplexShCoefficients out(static_cast<size_t>(sh::CoefficientCount(degree)));
  for (int n = 0; n <= degree; ++n) {
    out[sh::CoefficientIndex(n, 0)] = {real[sh::CoefficientIndex(n, 0)], 0.0};
    for (int m = 1; m <= n; ++m) {
      const std::complex<double> a(Sign(m) * real[sh::CoefficientIndex(n, m)] / std::numbers::sqrt2,
                                   -Sign(m) * real[sh::CoefficientIndex(n, -m)] / std::numbers::sqrt2);
      out[sh::CoefficientIndex(n, m)] = a;
      out[sh::CoefficientIndex(n, -m)] = Sign(m) * std::conj(a);
    }
  }
  return out;
}

StatusOr<ShSurface> ParseNistShText(const std::string& text, const std::string& origin,
                                    const NistShReadOptions& options) {
  if (options.degree < 0) return InvalidArgument(origin + ": requested degree must be ≥ 0");
  if (!(options.metres_per_unit > 0) || !std::isfinite(options.metres_per_unit)) {
    return InvalidArgument(origin + ": metres_per_unit must be positive and finite");
  }
  ComplexShCoefficients complex;
  std::istringstream in(text);
  std::string line_text;
  int line_number = 0, expected_n = 0, expected_m = 0;
  while (std::getline(in, line_text)) {
    ++line_number;
    if (line_text.find_first_not_of(" \t\r") == std::string::npos) continue;
    Line line;
    std::string why;
    if (!ParseLine(line_text, &line, &why)) {
      return InvalidArgument(origin + ":" + std::to_string(line_number) + ": " + why +
                             " (lines must read `n m Re Im`)");
    }
    if (line.n != expected_n || line.m != expected_m) {
      return InvalidArgument(origin + ":" + std::to_string(line_number) + ": found (n=" +
                             std::to_string(line.n) + ", m=" + std::to_string(line.m) +
                             ") where (n=" + std::to_string(expected_n) + ", m=" +
                             std::to_string(expected_m) +
                             ") belongs (n ascending, m descending from n to -n)");
    }
    complex.emplace_back(line.re, line.im);
    // Storage index n² + n + m; the file's order within a degree is m = n … −n.
    if (--expected_m < -expected_n) {
      ++expected_n;
      expected_m = expected_n;
    }
    if (expected_n > options.degree) break;  // truncation to the requested degree
  }
  if (complex.empty()) return InvalidArgument(origin + ": no coefficients (empty file)");
  if (expected_m != expected_n) {
    return InvalidArgument(origin + ": degree " + std::to_string(expected_n) +
                           " is incomplete (the file ends at m=" + std::to_string(expected_m + 1) +
                           ")");
  }
  const int file_degree = expected_n - 1;
  if (file_degree < options.degree) {
    return InvalidArgument(origin + ": degree mismatch: the file holds degree " +
                           std::to_string(file_degree) + ", degree " +
                           std::to_string(options.degree) + " was requested");
  }
  // The file lists m descending; reorder into n² + n + m storage.
  ComplexShCoefficients ordered(complex.size());
  size_t k = 0;
  for (int n = 0; n <= options.degree; ++n) {
    for (int m = n; m >= -n; --m) ordered[sh::CoefficientIndex(n, m)] = complex[k++];
  }
  auto real = ComplexToRealShCoefficients(ordered, options.degree);
  if (!real.ok()) return InvalidArgument(origin + ": " + real.status().message());
  auto surface = ShSurface::Create(options.degree, real.value() * options.metres_per_unit);
  if (!surface.ok()) return InvalidArgument(origin + ": " + surface.status().message());
  if (surface->coefficients()[0] <= 0) {
    return InvalidArgument(origin + ": the mean radius coefficient a_00 is not positive");
  }
  return surface;
}

StatusOr<ShSurface> ReadNistShFile(const std::string& path, const NistShReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound(path + ": cannot open the coefficient file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseNistShText(text.str(), path, options);
}

Status WriteNistShFile(const std::string& path, const ShSurface& surface, double metres_per_unit) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return NotFound(path + ": cannot create the coefficient file");
  const ComplexShCoefficients c =
      RealToComplexShCoefficients(surface.coefficients() / metres_per_unit, surface.degree());
  for (int n = 0; n <= surface.degree(); ++n) {
    for (int m = n; m >= -n; --m) {
      const std::complex<double> a = c[sh::CoefficientIndex(n, m)];
      std::fprintf(f, "%4d%4d%20.10f%20.10f\n", n, m, a.real(), a.imag());
    }
  }
  if (std::fclose(f) != 0) return Internal(path + ": write failed");
  return Status::Ok();
}

}  // namespace graindem
