#include "engine/physics/time_step.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>
#include <limits>

namespace graindem {

const char* TimeStepRuleName(TimeStepRule rule) {
  switch (rule) {
    case TimeStepRule::kRayleigh:
      return "rayleigh";
    case TimeStepRule::kContact:
      return "contact";
    case TimeStepRule::kAuto:
      return "auto";
  }
  return "?";
}

StatusOr<TimeStepRule> ParseTimeStepRule(const std::string& name, const std::string& field) {
  if (name == "rayleigh") return TimeStepRule::kRayleigh;
  if (name == "contact") return TimeStepRule::kContact;
  if (name == "auto") return TimeStepRule::kAuto;
  return InvalidArgument(field + " = '" + name +
                         "' is not a time-step rule; allowed: 'rayleigh', 'contact', 'auto'");
}

TimeStepChoice ChooseTimeStep(const std::vector<RayleighSphere>& spheres,
                              const TimeStepRequest& request) {
  TimeStepChoice c;
  c.rayleigh_time = std::numeric_limits<double>::infinity();
  for (const RayleighSphere& s : spheres) {
    const double t_r = RayleighTime(s.radius, s.density, s.youngs_modulus, s.poisson_ratio);
    if (t_r < c.rayleigh_time) {
      c.rayleigh_time = t_r;
      c.limiting_body = s.body;
      c.limiting_member = s.member;
      c.limiting_radius = s.radius;
    }
  }
  if (!std::isfinite(c.rayleigh_time)) {
    // No spheres: nothing constrains the step.
    c.given = request.time_step > 0.0;
    c.time_step = c.given ? request.time_step : request.fallback_step;
    c.fraction = 0.0;
    return c;
  }
  if (request.time_step > 0.0) {
    c.given = true;
    c.time_step = request.time_step;
    c.fraction = c.time_step / c.rayleigh_time;
    return c;
  }
  c.fraction =
      request.rayleigh_fraction > 0.0 ? request.rayleigh_fraction : kDefaultRayleighFraction;
  c.time_step = c.fraction * c.rayleigh_time;
  return c;
}

namespace {

// Unit directions probed for the most compliant contact normal of a member: 256 points of a
// Fibonacci sphere (neighbours ≈ 12° apart) plus the principal axes.
const std::vector<Vec3>& ProbeDirections() {
  static const std::vector<Vec3> dirs = [] {
    std::vector<Vec3> d;
    const int n = 256;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / n;
      const double rho = std::sqrt(1.0 - z * z);
      d.emplace_back(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
    }
    for (int k = 0; k < 3; ++k) {
      d.push_back(Vec3::Unit(k));
      d.push_back(-Vec3::Unit(k));
    }
    return d;
  }();
  return dirs;
}

// λmax(K̂^½ C K̂^½) for a contact on the member at `offset` (radius a) along body-frame normal n:
// C = 1/m + [r]ₓᵀ I⁻¹ [r]ₓ the compliance at the contact point r = offset + a n (velocity change
// per unit impulse, rotation included), K̂ = n nᵀ + s (1 − n nᵀ) the contact stiffness per unit
// normal stiffness (s = St/Sn, 0 without friction).
double ModeCompliance(double inv_mass, const Vec3& inv_inertia, const Vec3& offset, double a,
                      const Vec3& n, double s) {
  const Vec3 r = offset + a * n;
  Mat3 x;
  x << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  const Mat3 c = inv_mass * Mat3::Identity() + x.transpose() * inv_inertia.asDiagonal() * x;
  const Mat3 nn = n * n.transpose();
  const Mat3 k_half = nn + std::sqrt(s) * (Mat3::Identity() - nn);
  Eigen::SelfAdjointEigenSolver<Mat3> es;
  es.computeDirect(k_half * c * k_half, Eigen::EigenvaluesOnly);
  return es.eigenvalues()(2);
}

struct MemberBound {
  double phi = 0.0;         // ω² bound of this member against a rigid wall [1/s²]
  double compliance = 0.0;  // max over n of λmax(K̂^½ C K̂^½) [1/kg]
  double stiffness = 0.0;   // Sn at its largest overlap [N/m]
  double overlap = 0.0;     // [m]
  Index member = -1;        // index within its body
};

}  // namespace

LimitingContact StiffestContact(const std::vector<ContactStepBody>& bodies,
                                const MaterialTable& materials, const ContactLoad& load) {
  LimitingContact out;
  if (bodies.empty()) return out;
  // Material pairs present: the stiffest Y*, the largest St/Sn (frictional pairs only) and the
  // strongest damping over them (exact for one material, conservative otherwise).
  std::vector<Index> mats;
  for (const ContactStepBody& b : bodies) mats.push_back(b.material);
  for (Index w : load.wall_materials) mats.push_back(w);
  std::sort(mats.begin(), mats.end());
  mats.erase(std::unique(mats.begin(), mats.end()), mats.end());
  double y_eff = 0.0, s = 0.0, beta = 0.0;
  for (Index i : mats) {
    for (Index j : mats) {
      const PairCoefficients& p = materials.pair(i, j);
      y_eff = std::max(y_eff, p.y_eff);
      if (p.friction > 0.0) s = std::max(s, p.sqrt_st_over_sn * p.sqrt_st_over_sn);
      beta = std::max(beta, -p.beta);
    }
  }
  const double v = std::max(load.impact_speed, kMinImpactSpeed);
  double r_bound = 0.0, r_min = std::numeric_limits<double>::infinity();
  for (const ContactStepBody& b : bodies) {
    for (size_t m = 0; m < b.radii.size(); ++m) {
      r_bound = std::max(r_bound, b.offsets[m].norm() + b.radii[m]);
      r_min = std::min(r_min, b.radii[m]);
    }
  }
  // Strongest static contact force under the confining stress.
  const double force = kStressForceFactor * load.stress * 4.0 * r_bound * r_bound;
  const double zeta0 = std::sqrt(5.0 / 6.0) * beta;

  // Per body: the member of the largest wall-contact ω² (members pruned by an upper bound).
  std::vector<MemberBound> best(bodies.size());
  for (size_t k = 0; k < bodies.size(); ++k) {
    const ContactStepBody& b = bodies[k];
    const double inv_mass = 1.0 / b.mass;
    const Vec3 inv_inertia = b.inertia.cwiseInverse();
    const double i_min = b.inertia.minCoeff();
    const bool isotropic = b.inertia.maxCoeff() == i_min;
    std::vector<MemberBound> cand;
    std::vector<double> upper;
    for (size_t m = 0; m < b.radii.size(); ++m) {
      const double a = b.radii[m];
      const double d_impact = std::pow(15.0 * b.mass * v * v / (16.0 * y_eff * std::sqrt(a)), 0.4);
      const double d_static = std::pow(3.0 * force / (4.0 * y_eff * std::sqrt(a)), 2.0 / 3.0);
      MemberBound mb;
      mb.member = static_cast<Index>(m);
      mb.overlap = std::max(d_impact, d_static);
      mb.stiffness = 2.0 * y_eff * std::sqrt(a * mb.overlap);
      const double lever = b.offsets[m].norm() + a;
      cand.push_back(mb);
      upper.push_back(mb.stiffness * std::max(1.0, s) * (inv_mass + lever * lever / i_min));
    }
    std::vector<size_t> order(cand.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t x, size_t y) { return upper[x] > upper[y]; });
    for (size_t i : order) {
      if (upper[i] <= best[k].phi) break;
      MemberBound& mb = cand[i];
      const Vec3& off = b.offsets[i];
      if (isotropic && off.isZero(0.0)) {
        mb.compliance = ModeCompliance(inv_mass, inv_inertia, off, b.radii[i], Vec3::UnitZ(), s);
      } else {
        for (const Vec3& n : ProbeDirections()) {
          mb.compliance =
              std::max(mb.compliance, ModeCompliance(inv_mass, inv_inertia, off, b.radii[i], n, s));
        }
      }
      mb.phi = mb.stiffness * mb.compliance;
      if (mb.phi > best[k].phi) best[k] = mb;
    }
  }

  auto critical = [](double omega, double zeta) {
    return 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta);
  };
  double t_best = std::numeric_limits<double>::infinity();
  // Member against a rigid wall: R* = a, m* = m; exact for the member and direction found.
  size_t top = 0;
  for (size_t k = 1; k < bodies.size(); ++k) {
    if (best[k].phi > best[top].phi) top = k;
  }
  if (!load.wall_materials.empty()) {
    const ContactStepBody& b = bodies[top];
    const MemberBound& mb = best[top];
    const double omega = std::sqrt(mb.phi);
    const double zeta = zeta0 * std::sqrt(b.mass * mb.compliance);
    t_best = critical(omega, zeta);
    out.wall = true;
    out.body_a = b.body;
    out.member_a = b.first_member + mb.member;
    out.r_eff = b.radii[static_cast<size_t>(mb.member)];
    out.m_eff = 1.0 / mb.compliance;
    out.m_body = b.mass;
    out.overlap = mb.overlap;
    out.stiffness = mb.stiffness;
    out.omega = omega;
    out.damping_ratio = zeta;
    out.critical_step = t_best;
  }
  // Two members of different bodies: ω² ≤ ω_i² + ω_j² of their wall bounds (R* ≤ min radius and
  // m* ≤ min mass give a smaller Sn; the compliances add), for the two largest over distinct
  // bodies.
  size_t second = bodies.size();
  if (bodies[top].count >= 2) {
    second = top;
  } else {
    for (size_t k = 0; k < bodies.size(); ++k) {
      if (k == top) continue;
      if (second == bodies.size() || best[k].phi > best[second].phi) second = k;
    }
  }
  if (second < bodies.size()) {
    const ContactStepBody& a = bodies[top];
    const ContactStepBody& b = bodies[second];
    const MemberBound& ma = best[top];
    const MemberBound& mb = best[second];
    const double omega = std::sqrt(ma.phi + mb.phi);
    const double compliance = ma.compliance + mb.compliance;
    const double m_star = a.mass * b.mass / (a.mass + b.mass);
    const double zeta = zeta0 * std::sqrt(m_star * compliance);
    const double t = critical(omega, zeta);
    if (t < t_best) {
      t_best = t;
      const double ra = a.radii[static_cast<size_t>(ma.member)];
      const double rb = b.radii[static_cast<size_t>(mb.member)];
      out.wall = false;
      out.body_a = a.body;
      out.member_a = a.first_member + ma.member;
      out.body_b = second == top ? -1 : b.body;  // −1: another body of the same kind
      out.member_b = second == top ? -1 : b.first_member + mb.member;
      out.r_eff = ra * rb / (ra + rb);
      out.m_eff = 1.0 / compliance;
      out.m_body = m_star;
      out.overlap = std::max(ma.overlap, mb.overlap);
      out.stiffness = omega * omega / compliance;
      out.omega = omega;
      out.damping_ratio = zeta;
      out.critical_step = t;
    }
  }
  out.travel_step = r_min / (4.0 * v);
  return out;
}

std::vector<ContactStepBody> ContactStepBodiesOf(const Bodies& bodies,
                                                 const MemberSpheres& members) {
  std::vector<ContactStepBody> out;
  out.reserve(static_cast<size_t>(bodies.size()));
  for (Index b = 0; b < bodies.size(); ++b) {
    ContactStepBody k;
    k.mass = bodies.mass[static_cast<size_t>(b)];
    k.inertia = bodies.inertia[static_cast<size_t>(b)];
    k.body = b;
    k.first_member = bodies.first_member[static_cast<size_t>(b)];
    const Index end = bodies.first_member[static_cast<size_t>(b) + 1];
    for (Index m = k.first_member; m < end; ++m) {
      k.offsets.push_back(members.offset[static_cast<size_t>(m)]);
      k.radii.push_back(members.radius[static_cast<size_t>(m)]);
    }
    k.material = members.material[static_cast<size_t>(k.first_member)];
    out.push_back(std::move(k));
  }
  return out;
}

bool HasClumps(const std::vector<ContactStepBody>& bodies) {
  for (const ContactStepBody& b : bodies) {
    if (b.radii.size() > 1) return true;
  }
  return false;
}

TimeStepChoice ChooseTimeStep(const std::vector<RayleighSphere>& spheres,
                              const std::vector<ContactStepBody>& bodies,
                              const MaterialTable& materials, const TimeStepRequest& request) {
  TimeStepChoice c = ChooseTimeStep(spheres, request);
  const bool contact = request.rule == TimeStepRule::kContact ||
                       (request.rule == TimeStepRule::kAuto && HasClumps(bodies));
  if (!contact || bodies.empty()) return c;
  c.rule = TimeStepRule::kContact;
  c.load = request.load;
  c.load.impact_speed = std::max(c.load.impact_speed, kMinImpactSpeed);
  c.contact = StiffestContact(bodies, materials, request.load);
  if (request.time_step > 0.0) {
    c.given = true;
    c.time_step = request.time_step;
  } else {
    c.given = false;
    const double f =
        request.contact_fraction > 0.0 ? request.contact_fraction : kDefaultContactFraction;
    c.time_step = std::min(f * c.contact.critical_step, c.contact.travel_step);
  }
  c.fraction = c.time_step / c.contact.critical_step;
  return c;
}

std::string TimeStepChoice::Describe() const {
  char buf[1024];
  if (rule == TimeStepRule::kContact) {
    char which[256];
    if (contact.wall) {
      std::snprintf(which, sizeof which, "member sphere %d (body %d) against a wall",
                    static_cast<int>(contact.member_a), static_cast<int>(contact.body_a));
    } else if (contact.member_b < 0) {
      std::snprintf(which, sizeof which,
                    "member sphere %d (body %d) against the same member of a body of its kind",
                    static_cast<int>(contact.member_a), static_cast<int>(contact.body_a));
    } else {
      std::snprintf(which, sizeof which, "member spheres %d (body %d) and %d (body %d)",
                    static_cast<int>(contact.member_a), static_cast<int>(contact.body_a),
                    static_cast<int>(contact.member_b), static_cast<int>(contact.body_b));
    }
    std::snprintf(
        buf, sizeof buf,
        "%.4g s = %.4g t_crit (%s); t_crit = %.4g s = (2/ω)(√(1+ζ²)−ζ) of the stiffest contact, "
        "%s: R* = %.4g m, m_eff = %.4g kg (m* = %.4g kg), overlap %.4g m at %.4g m/s and "
        "%.4g Pa, Sn = %.4g N/m, ω = %.4g rad/s, ζ = %.3g%s; Rayleigh rule: t_R = %.4g s "
        "(member sphere %d, r = %.4g m)",
        time_step, fraction, given ? "given" : "contact rule", contact.critical_step, which,
        contact.r_eff, contact.m_eff, contact.m_body, contact.overlap, load.impact_speed,
        load.stress, contact.stiffness, contact.omega, contact.damping_ratio,
        !given && time_step == contact.travel_step ? "; limited by travel r_min/(4v)" : "",
        rayleigh_time, static_cast<int>(limiting_member), limiting_radius);
    return buf;
  }
  if (limiting_member < 0) {
    std::snprintf(buf, sizeof buf, "%.4g s %s (no spheres: no Rayleigh limit)", time_step,
                  given ? "given" : "from the duration");
    return buf;
  }
  std::snprintf(buf, sizeof buf,
                "%.4g s = %.4g t_R (%s); t_R = %.4g s of member sphere %d (body %d, r = %.4g m), "
                "the smallest Rayleigh time",
                time_step, fraction, given ? "given" : "Rayleigh rule", rayleigh_time,
                static_cast<int>(limiting_member), static_cast<int>(limiting_body),
                limiting_radius);
  return buf;
}

std::vector<RayleighSphere> RayleighSpheresOf(const Bodies& bodies, const MemberSpheres& members,
                                              const MaterialTable& materials, double density) {
  std::vector<RayleighSphere> out;
  out.reserve(static_cast<size_t>(members.size()));
  for (Index m = 0; m < members.size(); ++m) {
    const Index b = members.body[m];
    const Material& mat = materials.material(members.material[m]);
    RayleighSphere s;
    s.radius = members.radius[m];
    s.density = density > 0.0 ? density : bodies.mass[b] / bodies.volume[b];
    s.youngs_modulus = mat.youngs_modulus_pa;
    s.poisson_ratio = mat.poisson_ratio;
    s.body = b;
    s.member = m;
    out.push_back(s);
  }
  return out;
}

}  // namespace graindem
