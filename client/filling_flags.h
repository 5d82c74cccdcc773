// The sphere-filling options shared by `graindem templates build` and `templates from-ct`:
//   --method optimized|paper  (default optimized; docs/shape-pipeline.md)
//   --max-spheres N           members at most (optimized: [1, 1000], default 30; paper: 0 = no cap)
//   --rmin R                  smallest member radius × r_eq (both methods)
//   --protrusion P --target-volume V --target-moments M --voxels N --iterations N (optimized)
//   --dmin D --pmax P --order O (paper)
//   --seed S                  (both)
// Options of the other method are refused with an error naming them.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "engine/core/status.h"
#include "engine/shape/shape_template.h"

namespace graindem::client {

class FillingFlags {
 public:
  void Register(CLI::App* app) {
    app->add_option("--method", method_,
                    "sphere filling: optimized (default) or paper (Ferellec-McDowell)")
        ->check(CLI::IsMember({"optimized", "paper"}))
        ->capture_default_str();
    max_spheres_opt_ = app->add_option(
        "--max-spheres", max_spheres_,
        "members per clump at most (optimized: 1..1000, default 30; paper: 0 = no cap)");
    app->add_option("--rmin", r_min_,
                    "smallest member radius, as a fraction of the equivalent radius r_eq")
        ->capture_default_str();
    paper_only_.push_back(app->add_option("--dmin", d_min_, "paper: d_min, as a fraction of r_eq")
                              ->capture_default_str());
    paper_only_.push_back(
        app->add_option("--pmax", p_max_, "paper: p_max, share of surface vertices sampled (0, 1]")
            ->capture_default_str());
    paper_only_.push_back(
        app->add_option("--order", order_, "paper: start-vertex order, random or largest_first")
            ->check(CLI::IsMember({"random", "largest_first"}))
            ->capture_default_str());
    optimized_only_.push_back(
        app->add_option("--protrusion", protrusion_,
                        "optimized: how far a member may reach beyond the surface, x r_eq [0, 0.5]")
            ->capture_default_str());
    optimized_only_.push_back(
        app->add_option(
               "--target-volume", target_volume_,
               "optimized: stop adding members once |volume deviation| <= this fraction (0: off)")
            ->capture_default_str());
    optimized_only_.push_back(
        app->add_option(
               "--target-moments", target_moments_,
               "optimized: ... and mean |principal-moment deviation| <= this fraction (0: off)")
            ->capture_default_str());
    optimized_only_.push_back(
        app->add_option("--voxels", voxels_, "optimized: voxels per equivalent radius [6, 40]")
            ->capture_default_str());
    optimized_only_.push_back(
        app->add_option("--iterations", iterations_, "optimized: optimisation steps [0, 5000]")
            ->capture_default_str());
    app->add_option("--seed", seed_, "random seed of the filling")->capture_default_str();
  }

  // Fills the method and its parameters into `shape`; errors name the option and its range.
  Status Apply(ShapeTemplateOptions* shape) const {
    auto method = ParseFillingMethod(method_);
    if (!method.ok()) return method.status();
    shape->method = method.value();
    const bool paper = shape->method == FillingMethod::kPaper;
    for (const CLI::Option* opt : paper ? optimized_only_ : paper_only_) {
      if (opt->count() > 0) {
        return InvalidArgument(opt->get_name() + " applies only to --method " +
                               (paper ? "optimized" : "paper"));
      }
    }
    if (paper) {
      SphereFillingParameters& f = shape->filling;
      f.d_min = d_min_;
      f.r_min = r_min_;
      f.p_max = p_max_;
      f.seed = seed_;
      f.max_spheres = max_spheres_opt_->count() > 0 ? max_spheres_ : 0;
      auto order = ParseFillingOrder(order_);
      if (!order.ok()) return order.status();
      f.order = order.value();
      if (f.max_spheres < 0) {
        return InvalidArgument(
            "--max-spheres = " + std::to_string(f.max_spheres) +
            " is outside the allowed range [0, ∞) for --method paper (0: no cap)");
      }
      if (!(f.d_min >= 0.0 && f.d_min < 1.0))
        return InvalidArgument("--dmin must be in [0, 1) (x r_eq)");
      if (!(f.r_min >= 0.0 && f.r_min < 1.0))
        return InvalidArgument("--rmin must be in [0, 1) (x r_eq)");
      if (!(f.p_max > 0.0 && f.p_max <= 1.0)) return InvalidArgument("--pmax must be in (0, 1]");
      return ValidateSphereFillingParameters(f);
    }
    OptimizedFillingParameters& o = shape->optimized;
    if (max_spheres_opt_->count() > 0) o.max_spheres = max_spheres_;
    o.r_min = r_min_;
    o.protrusion = protrusion_;
    o.target_volume_deviation = target_volume_;
    o.target_moment_deviation = target_moments_;
    o.voxels_per_radius = voxels_;
    o.iterations = iterations_;
    o.seed = seed_;
    // The same ranges as ValidateOptimizedFillingParameters, named as options.
    if (o.max_spheres < 1 || o.max_spheres > 1000) {
      return InvalidArgument("--max-spheres = " + std::to_string(o.max_spheres) +
                             " is outside the allowed range [1, 1000] for --method optimized");
    }
    if (!(o.r_min > 0.0 && o.r_min < 1.0))
      return InvalidArgument("--rmin must be in (0, 1) (x r_eq) for --method optimized");
    if (!(o.protrusion >= 0.0 && o.protrusion <= 0.5))
      return InvalidArgument("--protrusion must be in [0, 0.5] (x r_eq)");
    if (!(o.target_volume_deviation >= 0.0 && o.target_volume_deviation < 1.0)) {
      return InvalidArgument("--target-volume must be in [0, 1) (a fraction; 0: off)");
    }
    if (!(o.target_moment_deviation >= 0.0 && o.target_moment_deviation < 1.0)) {
      return InvalidArgument("--target-moments must be in [0, 1) (a fraction; 0: off)");
    }
    if (o.voxels_per_radius < 6 || o.voxels_per_radius > 40)
      return InvalidArgument("--voxels must be in [6, 40]");
    if (o.iterations < 0 || o.iterations > 5000)
      return InvalidArgument("--iterations must be in [0, 5000]");
    return ValidateOptimizedFillingParameters(o);
  }

 private:
  std::string method_ = "optimized";
  int max_spheres_ = OptimizedFillingParameters{}.max_spheres;
  double r_min_ = OptimizedFillingParameters{}.r_min;
  double d_min_ = SphereFillingParameters{}.d_min;
  double p_max_ = SphereFillingParameters{}.p_max;
  std::string order_ = "random";
  double protrusion_ = OptimizedFillingParameters{}.protrusion;
  double target_volume_ = 0.0;
  double target_moments_ = 0.0;
  int voxels_ = OptimizedFillingParameters{}.voxels_per_radius;
  int iterations_ = OptimizedFillingParameters{}.iterations;
  std::uint64_t seed_ = 1;
  CLI::Option* max_spheres_opt_ = nullptr;
  std::vector<CLI::Option*> paper_only_;
  std::vector<CLI::Option*> optimized_only_;
};

}  // namespace graindem::client
