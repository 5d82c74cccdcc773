// The batched Hertz–Mindlin law for AVX2 (contact_batch.h). This translation unit alone is
// compiled with -mavx2 -ffp-contract=off; nothing here runs unless contact_batch.cc found AVX2
// on the CPU, and it exports only a table of function pointers (data, no code runs on load).
// Every expression follows hertz_mindlin.h operation by operation, in the same order.
#include <immintrin.h>

#include "engine/physics/contact_batch.h"

namespace graindem {
namespace {

typedef double V __attribute__((vector_size(32)));

inline V Load(const double* p) { return _mm256_load_pd(p); }
inline void Store(double* p, V v) { _mm256_store_pd(p, v); }
inline V Splat(double x) { return _mm256_set1_pd(x); }
inline V Sqrt(V x) { return _mm256_sqrt_pd(x); }
inline V Abs(V x) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x); }
inline bool Any(V mask) { return _mm256_movemask_pd(mask) != 0; }
// Lane-wise a ? b : c for a comparison mask a.
inline V Select(V mask, V b, V c) { return _mm256_blendv_pd(c, b, mask); }
inline V Greater(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
inline V GreaterEqual(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GE_OQ); }
inline V Less(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
inline V NotEqual(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_NEQ_UQ); }

constexpr double kSqrtFiveSixths = 0.91287092917527685576161630466800355658790782499663875;

template <bool kFriction, bool kRolling, bool kLimitForce, bool kUniform>
bool HertzMindlinLanes(double* fields, std::int32_t stride, std::int32_t count,
                       const double* uniform, double dt, bool update_shear) {
  double* field[kBatchFields];
  for (int f = 0; f < kBatchFields; ++f) field[f] = fields + static_cast<long>(f) * stride;
  const V zero = Splat(0.0), vdt = Splat(dt);
  V deep = zero;
  for (std::int32_t c = 0; c < count; c += kBatchLanes) {
    auto in = [&](int f) { return Load(field[f] + c); };
    auto out = [&](int f, V v) { Store(field[f] + c, v); };
    auto coef = [&](int f) {
      if constexpr (kUniform) return Splat(uniform[f - kBatchYEff]);
      else return in(f);
    };
    // Geometry (contact_kernels.cc): normal, overlap, R*, m*, lever arms.
    const V r = Sqrt(in(kBatchRsq));
    const V radi = in(kBatchRadI), radj = in(kBatchRadJ);
    const V radsum = radi + radj;
    const V overlap = radsum - r;
    deep = _mm256_or_pd(deep, GreaterEqual(overlap, in(kBatchLimit)));
    const V nx = in(kBatchDx) / r, ny = in(kBatchDy) / r, nz = in(kBatchDz) / r;
    const V r_eff = radi * radj / radsum;
    const V mi = in(kBatchMassI), mj = in(kBatchMassJ);
    const V m_eff = mi * mj / (mi + mj);
    const V arm_i = radi - Splat(0.5) * overlap;
    const V arm_j = radj - Splat(0.5) * overlap;
    // The law (hertz_mindlin.h).
    const V vrx = in(kBatchVx), vry = in(kBatchVy), vrz = in(kBatchVz);
    const V vn = vrx * nx + vry * ny + vrz * nz;
    const V y_eff = coef(kBatchYEff);
    const V sqrtval = Sqrt(r_eff * overlap);
    const V sn = Splat(2.0) * y_eff * sqrtval;
    const V kn = Splat(4.0 / 3.0) * y_eff * sqrtval;
    const V gamma_n = Splat(-2.0 * kSqrtFiveSixths) * coef(kBatchBeta) * Sqrt(sn * m_eff);
    V fn = kn * overlap - gamma_n * vn;
    if constexpr (kLimitForce) fn = Select(Less(fn, zero), zero, fn);
    V fx = fn * nx, fy = fn * ny, fz = fn * nz;
    V tix = zero, tiy = zero, tiz = zero, tjx = zero, tjy = zero, tjz = zero;
    const V wix = in(kBatchWix), wiy = in(kBatchWiy), wiz = in(kBatchWiz);
    const V wjx = in(kBatchWjx), wjy = in(kBatchWjy), wjz = in(kBatchWjz);

    if constexpr (kFriction) {
      const V wrx = arm_i * wix + arm_j * wjx;
      const V wry = arm_i * wiy + arm_j * wjy;
      const V wrz = arm_i * wiz + arm_j * wjz;
      const V vtrx = vrx - vn * nx + (ny * wrz - nz * wry);
      const V vtry = vry - vn * ny + (nz * wrx - nx * wrz);
      const V vtrz = vrz - vn * nz + (nx * wry - ny * wrx);
      V sx = in(kBatchSx), sy = in(kBatchSy), sz = in(kBatchSz);
      if (update_shear) {
        sx += vtrx * vdt;
        sy += vtry * vdt;
        sz += vtrz * vdt;
        const V rsht = sx * nx + sy * ny + sz * nz;
        sx -= rsht * nx;
        sy -= rsht * ny;
        sz -= rsht * nz;
      }
      const V kt = Splat(8.0) * coef(kBatchGEff) * sqrtval;
      const V shear_mag = Sqrt(sx * sx + sy * sy + sz * sz);
      V ftx = -kt * sx, fty = -kt * sy, ftz = -kt * sz;
      const V ft_shear = kt * shear_mag;
      const V ft_friction = coef(kBatchMu) * Abs(fn);
      const V sliding = Greater(ft_shear, ft_friction);
      // Sliding with history: Ft scaled to μ|Fn| and the history to match; sliding without
      // history: Ft = 0; sticking: tangential damping.
      const V slide_scaled = _mm256_and_pd(sliding, NotEqual(shear_mag, zero));
      const V slide_zero = _mm256_andnot_pd(NotEqual(shear_mag, zero), sliding);
      const V ratio = ft_friction / ft_shear;
      const V gamma_t = gamma_n * coef(kBatchStSn);
      const V sx_ftx = ftx * ratio, sx_fty = fty * ratio, sx_ftz = ftz * ratio;
      sx = Select(slide_scaled, -sx_ftx / kt, sx);
      sy = Select(slide_scaled, -sx_fty / kt, sy);
      sz = Select(slide_scaled, -sx_ftz / kt, sz);
      ftx = Select(sliding, Select(slide_zero, zero, sx_ftx), ftx - gamma_t * vtrx);
      fty = Select(sliding, Select(slide_zero, zero, sx_fty), fty - gamma_t * vtry);
      ftz = Select(sliding, Select(slide_zero, zero, sx_ftz), ftz - gamma_t * vtrz);
      out(kBatchSx, sx);
      out(kBatchSy, sy);
      out(kBatchSz, sz);
      fx += ftx;
      fy += fty;
      fz += ftz;
      const V torx = ny * ftz - nz * fty;
      const V tory = nz * ftx - nx * ftz;
      const V torz = nx * fty - ny * ftx;
      tix = -arm_i * torx;
      tiy = -arm_i * tory;
      tiz = -arm_i * torz;
      tjx = -arm_j * torx;
      tjy = -arm_j * tory;
      tjz = -arm_j * torz;
    }

    if constexpr (kRolling) {
      const V wx = wix - wjx, wy = wiy - wjy, wz = wiz - wjz;
      const V w_mag = Sqrt(wx * wx + wy * wy + wz * wz);
      const V rolling = Greater(w_mag, zero);
      const V scale = coef(kBatchMuR) * kn * overlap * r_eff / w_mag;
      V rx = scale * wx, ry = scale * wy, rz = scale * wz;
      const V along = rx * nx + ry * ny + rz * nz;
      rx -= along * nx;
      ry -= along * ny;
      rz -= along * nz;
      tix = Select(rolling, tix - rx, tix);
      tiy = Select(rolling, tiy - ry, tiy);
      tiz = Select(rolling, tiz - rz, tiz);
      tjx = Select(rolling, tjx + rx, tjx);
      tjy = Select(rolling, tjy + ry, tjy);
      tjz = Select(rolling, tjz + rz, tjz);
    }
    out(kBatchFx, fx);
    out(kBatchFy, fy);
    out(kBatchFz, fz);
    out(kBatchTix, tix);
    out(kBatchTiy, tiy);
    out(kBatchTiz, tiz);
    out(kBatchTjx, tjx);
    out(kBatchTjy, tjy);
    out(kBatchTjz, tjz);
  }
  return Any(deep);
}

template <bool kFriction, bool kRolling, bool kLimitForce>
bool HertzMindlinBatch(double* fields, std::int32_t stride, std::int32_t count,
                       const double* uniform, double dt, bool update_shear) {
  return uniform != nullptr
             ? HertzMindlinLanes<kFriction, kRolling, kLimitForce, true>(fields, stride, count,
                                                                         uniform, dt, update_shear)
             : HertzMindlinLanes<kFriction, kRolling, kLimitForce, false>(fields, stride, count,
                                                                          uniform, dt, update_shear);
}

}  // namespace

// Indexed by friction | rolling << 1 | limit_force << 2 (contact_batch.cc).
extern const ContactBatchLaw kContactBatchLawsAvx2[8];
const ContactBatchLaw kContactBatchLawsAvx2[8] = {
    &HertzMindlinBatch<false, false, false>, &HertzMindlinBatch<true, false, false>,
    &HertzMindlinBatch<false, true, false>,  &HertzMindlinBatch<true, true, false>,
    &HertzMindlinBatch<false, false, true>,  &HertzMindlinBatch<true, false, true>,
    &HertzMindlinBatch<false, true, true>,   &HertzMindlinBatch<true, true, true>,
};

}  // namespace graindem
