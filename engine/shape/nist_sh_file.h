// NIST/VCCTL spherical-harmonic coefficient files ("anm" files): one complex coefficient a_nm
// per line, `n m Re Im`, ordered by n ascending and, within n, m descending (n … −n). They
// expand r(θ, φ) = Σ a_nm Y_nm in the complex harmonics of the VCCTL code,
//   Y_nm = (−1)^m K_nm P_n^m(cos θ) e^{imφ} (m ≥ 0),  Y_n,−m = (−1)^m conj(Y_nm),
// with P_n^m carrying no phase factor of its own (Arfken's convention), and a real surface
// requires a_n,−m = (−1)^m conj(a_nm). The conversion to the engine's real basis is exact:
//   a_nm Y_nm + a_n,−m Y_n,−m = 2 Re(a_nm Y_nm) = 2 (−1)^m K_nm P_n^m (Re a_nm cos mφ − Im a_nm sin mφ),
// and with the real functions √2 K P cos mφ and √2 K P sin mφ this reads
//   c_n0 = Re a_n0,  c_nm = (−1)^m √2 Re a_nm,  c_n,−m = −(−1)^m √2 Im a_nm  (m > 0).
// (A different phase convention would only rotate the particle by π about z; volume and
// principal moments would not change.)
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/shape/sh_surface.h"

namespace graindem {

// Complex coefficients indexed like the real ones, n² + n + m.
using ComplexShCoefficients = std::vector<std::complex<double>>;

// Checks the reality condition a_n,−m = (−1)^m conj(a_nm) (to `tolerance` times the largest
// coefficient magnitude) and converts. Fails naming the first (n, m) that violates it.
StatusOr<Eigen::VectorXd> ComplexToRealShCoefficients(const ComplexShCoefficients& complex,
                                                      int degree, double tolerance = 1e-9);
ComplexShCoefficients RealToComplexShCoefficients(const Eigen::VectorXd& real, int degree);

struct NistShReadOptions {
  // Degree to keep. Files of higher degree are truncated (the NIST sets go to 30); a file of
  // lower degree is an error, so a template never silently loses resolution.
  int degree = 15;
  // Metres per length unit of the file. The VCCTL database does not state its unit; its fine
  // aggregate radii (0.1–1.3 for MA106A-1-fine) read as millimetres, hence the default.
  double metres_per_unit = 1e-3;
};

// Reads and validates one file: every line must parse as `n m Re Im` with finite numbers, the
// (n, m) order must be the one above, each degree must be complete, Im a_n0 = 0 and the
// reality condition must hold.
StatusOr<ShSurface> ReadNistShFile(const std::string& path, const NistShReadOptions& options = {});
// The same from the text of a file; `origin` names it in error messages.
StatusOr<ShSurface> ParseNistShText(const std::string& text, const std::string& origin,
                                    const NistShReadOptions& options = {});

// Writes a surface in the same format (`%4d%4d%20.10f%20.10f`), lengths divided by
// metres_per_unit.
Status WriteNistShFile(const std::string& path, const ShSurface& surface,
                       double metres_per_unit = 1e-3);

}  // namespace graindem
