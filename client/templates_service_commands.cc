#include "client/templates_service_commands.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "client/templates_command.h"
#include "engine/shape/nist_sh_file.h"
#include "graindem/v1/templates.grpc.pb.h"

namespace graindem::client {
namespace {

// ---- The Templates service of graindemd -------------------------------------------------------

constexpr int kExitInvalid = 2;

const char* KindText(v1::TemplateKind k) {
  switch (k) {
    case v1::TEMPLATE_KIND_SPHERE:
      return "sphere";
    case v1::TEMPLATE_KIND_CLUMP:
      return "clump";
    default:
      return "unspecified";
  }
}

std::unique_ptr<v1::Templates::Stub> ConnectTemplates(const ConnectionOptions& c) {
  return v1::Templates::NewStub(OpenChannel(c));
}

void PrintTemplateHeader(size_t name_width) {
  std::printf("%-*s %-6s %7s %11s %10s %10s %8s %9s  %s\n", static_cast<int>(name_width), "name",
              "kind", "spheres", "d_eq [mm]", "sphericity", "elongation", "flatness", "convexity",
              "library");
}

void PrintTemplateRow(const v1::ShapeTemplate& t, size_t name_width) {
  std::printf("%-*s %-6s %7d %11.4f %10.4f %10.4f %8.4f %9.4f  %s\n", static_cast<int>(name_width),
              t.name().c_str(), KindText(t.kind()), t.sphere_count(),
              1e3 * t.equivalent_diameter_m(), t.sphericity(), t.elongation(), t.flatness(),
              t.convexity(), t.library().c_str());
}

void PrintMemberSpheres(const v1::ShapeTemplate& t, const char* indent) {
  if (t.spheres_size() == 0) return;
  std::printf("%s%5s %12s %12s %12s %12s\n", indent, "#", "x [mm]", "y [mm]", "z [mm]",
              "radius [mm]");
  for (int k = 0; k < t.spheres_size(); ++k) {
    const v1::MemberSphere& m = t.spheres(k);
    std::printf("%s%5d %12.6f %12.6f %12.6f %12.6f\n", indent, k + 1, 1e3 * m.x_m(), 1e3 * m.y_m(),
                1e3 * m.z_m(), 1e3 * m.radius_m());
  }
}

void PrintTemplateDetail(const v1::ShapeTemplate& t) {
  std::printf("name:                        %s\n", t.name().c_str());
  std::printf("kind:                        %s\n", KindText(t.kind()));
  std::printf("source:                      %s\n", t.source().c_str());
  std::printf("library:                     %s\n", t.library().c_str());
  std::printf("member spheres:              %d\n", t.sphere_count());
  std::printf("volume [m^3]:                %.10e\n", t.volume_m3());
  std::printf("equivalent diameter [mm]:    %.6f\n", 1e3 * t.equivalent_diameter_m());
  std::printf("surface area [m^2]:          %.10e\n", t.surface_area_m2());
  std::printf("sphericity:                  %.6f\n", t.sphericity());
  std::printf("elongation (I/L):            %.6f\n", t.elongation());
  std::printf("flatness (S/I):              %.6f\n", t.flatness());
  std::printf("convexity (V/V_hull):        %.6f\n", t.convexity());
  std::printf("principal moments per unit density [m^5]: %.10e %.10e %.10e\n",
              t.principal_moment_1_m5(), t.principal_moment_2_m5(), t.principal_moment_3_m5());
  std::printf("clump volume deviation:      %+.4f %%\n", 100.0 * t.clump_volume_deviation());
  std::printf("clump mean moment deviation: %.4f %%\n", 100.0 * t.clump_mean_moment_deviation());
  if (t.kind() == v1::TEMPLATE_KIND_CLUMP) {
    std::printf("filling method:              %s\n", t.filling_method().c_str());
    const double r_eq = 0.5 * t.equivalent_diameter_m();
    std::printf("smallest member radius:      %.6f mm (%.4f r_eq)\n", 1e3 * t.smallest_member_radius_m(),
                r_eq > 0 ? t.smallest_member_radius_m() / r_eq : 0.0);
    if (t.fidelity_measured()) {
      std::printf("clump IoU with the grain:    %.4f\n", t.clump_iou());
      std::printf("largest surface distance:    %.4f r_eq grain->clump, %.4f r_eq clump->grain\n",
                  t.surface_distance_grain_to_clump_r_eq(), t.surface_distance_clump_to_grain_r_eq());
    } else {
      std::printf("clump IoU, surface distance: not measured (older library)\n");
    }
    std::printf("build time [s]:              %.3f\n", t.build_seconds());
  }
  if (t.spheres_size() > 0) {
    std::printf("member spheres (body frame: centre of mass, principal axes):\n");
    PrintMemberSpheres(t, "  ");
  }
}

// A validator for a real flag value in the open interval (0, 1), or (0, 1] with `closed_top`.
CLI::Validator UnitInterval(bool closed_top) {
  const std::string range = closed_top ? "(0, 1]" : "(0, 1)";
  return CLI::Validator(
      [closed_top, range](std::string& text) -> std::string {
        double v = 0;
        try {
          size_t used = 0;
          v = std::stod(text, &used);
          if (used != text.size()) return "'" + text + "' is not a number";
        } catch (const std::exception&) {
          return "'" + text + "' is not a number";
        }
        const bool ok = v > 0.0 && (closed_top ? v <= 1.0 : v < 1.0);
        return ok ? std::string() : text + " is outside the allowed range " + range;
      },
      range);
}

int CreateError(const std::string& message) {
  std::fprintf(stderr, "error: templates create: %s\n", message.c_str());
  return kExitInvalid;
}

}  // namespace

std::string TemplateName(const std::string& given) {
  return given.rfind("templates/", 0) == 0 ? given : "templates/" + given;
}

TemplateServiceCommands::TemplateServiceCommands(CLI::App* templates) {
  // The template library of graindemd.
  connection_ = ConnectionFromEnvironment();
  list_ = templates->add_subcommand("list", "list the templates on graindemd (every page)");
  list_->add_flag("--full", list_full_, "with the member spheres of each template");
  list_->add_option("--page-size", list_page_size_, "templates per call")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  get_ =
      templates->add_subcommand("get", "show one template on graindemd, with its member spheres");
  get_->add_option("name", name_, "template name (templates/{id} or {id})")->required();
  delete_ = templates->add_subcommand(
      "delete", "delete a template made by `templates create` (library \"created\")");
  delete_->add_option("name", name_, "template name (templates/{id} or {id})")->required();

  create_ = templates->add_subcommand(
      "create",
      "make templates on graindemd from one particle (--sh coefficient file, --points point "
      "file; read here and sent in the request) or as virtual sand (--virtual-sand N); runs as "
      "a job whose name is printed");
  TemplatesCreateFlags& c = create_flags_;
  create_
      ->add_option("--id", c.id,
                   "template id ([a-z0-9-], starting with a letter); virtual sand makes "
                   "ID-001, ID-002, ...")
      ->required();
  CLI::Option* sh =
      create_
          ->add_option("--sh", c.sh_file,
                       "NIST/VCCTL spherical-harmonic coefficient file (*.dat, `n m Re Im`)")
          ->check(CLI::ExistingFile);
  CLI::Option* points = create_
                            ->add_option("--points", c.points_file,
                                         "surface points of one particle (`x y z` per line)")
                            ->check(CLI::ExistingFile);
  CLI::Option* sand = create_
                          ->add_option("--virtual-sand", c.virtual_sand,
                                       "generate this many virtual sand particles")
                          ->check(CLI::Range(1, 1000));
  sh->excludes(points)->excludes(sand);
  points->excludes(sand);
  length_unit_option_ = create_
                            ->add_option("--length-unit", c.metres_per_unit,
                                         "metres per length unit of --sh / --points files")
                            ->check(CLI::PositiveNumber)
                            ->capture_default_str();
  degree_option_ = create_
                       ->add_option("--degree", c.degree,
                                    "spherical-harmonic degree kept from --sh or fitted to "
                                    "--points [15]")
                       ->check(CLI::Range(1, 30));
  create_
      ->add_option("--from", c.from,
                   "source templates of the virtual sand, comma-separated [every clump of the "
                   "built-in library]")
      ->delimiter(',')
      ->needs(sand);
  create_->add_option("--seed", c.seed, "seed of the virtual sand [1]")->needs(sand);
  create_->add_option("--method", c.method, "sphere filling: optimized or paper (Ferellec-McDowell) [optimized]")
      ->check(CLI::IsMember({"optimized", "paper"}));
  create_->add_option("--dmin", c.d_min, "paper: d_min, x equivalent radius, (0, 1) [0.05]")
      ->check(UnitInterval(false));
  create_->add_option("--rmin", c.r_min, "smallest member radius, x equivalent radius, (0, 1) [0.10]")
      ->check(UnitInterval(false));
  create_
      ->add_option("--pmax", c.p_max, "paper: p_max, share of surface vertices tried, (0, 1] [0.20]")
      ->check(UnitInterval(true));
  create_->add_option("--max-spheres", c.max_spheres, "members per clump at most [optimized: 30; paper: 0 = none]")
      ->check(CLI::Range(0, 1000000));
  create_->add_option("--protrusion", c.protrusion, "optimized: reach beyond the surface, x equivalent radius, [0, 0.5] [0.10]")
      ->check(CLI::Range(0.0, 0.5));
  create_->add_option("--target-volume", c.target_volume, "optimized: stop once |volume deviation| <= this fraction [0: off]")
      ->check(CLI::Range(0.0, 0.999));
  create_->add_option("--target-moments", c.target_moments, "optimized: ... and mean |moment deviation| <= this [0: off]")
      ->check(CLI::Range(0.0, 0.999));
  create_->add_option("--voxels", c.voxels, "optimized: voxels per equivalent radius, [6, 40] [16]")
      ->check(CLI::Range(6, 40));
  create_->add_option("--filling-seed", c.filling_seed, "seed of the sphere filling [1]");
  create_
      ->add_option("--level", c.mesh_level, "icosphere level of the surface vertices, [1, 6] [4]")
      ->check(CLI::Range(1, 6));
  create_->add_option("--request-id", c.request_id,
                      "idempotency key: resending with it returns the same job (default: random)");
  create_->add_option("--job-id", c.job_id, "job id to use (jobs/{id}, [a-z0-9-])");
  create_->add_option("--name", c.display_name, "display name of the job");
  create_->add_flag("--watch", c.watch,
                    "follow the job until it ends, then show the templates made");
  for (CLI::App* cmd : {list_, get_, create_, delete_}) AddConnectionOptions(cmd, connection_);
}

bool TemplateServiceCommands::Selected() const {
  return list_->parsed() || get_->parsed() || create_->parsed() || delete_->parsed();
}

int TemplateServiceCommands::Run() const {
  if (list_->parsed()) return List();
  if (get_->parsed()) return Get();
  if (create_->parsed()) return Create();
  return Delete();
}

int TemplateServiceCommands::List() const {
  auto stub = ConnectTemplates(connection_);
  v1::ListTemplatesRequest request;
  request.set_page_size(list_page_size_);
  request.set_view(list_full_ ? v1::TEMPLATE_VIEW_FULL : v1::TEMPLATE_VIEW_BASIC);
  v1::ListTemplatesResponse all;
  for (int page = 0; page < 100000; ++page) {
    grpc::ClientContext ctx;
    PrepareContext(ctx, connection_, true);
    v1::ListTemplatesResponse response;
    if (grpc::Status s = stub->ListTemplates(&ctx, request, &response); !s.ok()) {
      return ReportRpcError(s);
    }
    for (v1::ShapeTemplate& t : *response.mutable_templates()) *all.add_templates() = std::move(t);
    all.set_total_size(response.total_size());
    if (response.next_page_token().empty()) break;
    request.set_page_token(response.next_page_token());
  }
  if (connection_.json) {
    std::printf("%s\n", MessageToJsonLine(all).c_str());
    return 0;
  }
  size_t width = 4;
  for (const v1::ShapeTemplate& t : all.templates()) width = std::max(width, t.name().size());
  PrintTemplateHeader(width);
  for (const v1::ShapeTemplate& t : all.templates()) {
    PrintTemplateRow(t, width);
    PrintMemberSpheres(t, "    ");
  }
  std::printf("%d templates\n", all.templates_size());
  return 0;
}

int TemplateServiceCommands::Get() const {
  auto stub = ConnectTemplates(connection_);
  grpc::ClientContext ctx;
  PrepareContext(ctx, connection_, true);
  v1::GetTemplateRequest request;
  request.set_name(TemplateName(name_));
  request.set_view(v1::TEMPLATE_VIEW_FULL);
  v1::ShapeTemplate t;
  if (grpc::Status s = stub->GetTemplate(&ctx, request, &t); !s.ok()) return ReportRpcError(s);
  if (connection_.json) {
    std::printf("%s\n", MessageToJsonLine(t).c_str());
  } else {
    PrintTemplateDetail(t);
  }
  return 0;
}

int TemplateServiceCommands::Create() const {
  const TemplatesCreateFlags& f = create_flags_;
  v1::CreateTemplateRequest request;
  v1::TemplateBuildSpec& spec = *request.mutable_spec();
  spec.set_template_id(f.id);
  const int sources =
      (f.sh_file.empty() ? 0 : 1) + (f.points_file.empty() ? 0 : 1) + (f.virtual_sand > 0 ? 1 : 0);
  if (sources != 1) return CreateError("give one of --sh FILE, --points FILE or --virtual-sand N");
  if (f.virtual_sand > 0 && (length_unit_option_->count() > 0 || degree_option_->count() > 0)) {
    return CreateError("--length-unit and --degree go with --sh or --points, not --virtual-sand");
  }
  if (!f.sh_file.empty()) {
    NistShReadOptions read;
    read.degree = f.degree == 0 ? 15 : f.degree;
    read.metres_per_unit = f.metres_per_unit;
    StatusOr<ShSurface> surface = ReadNistShFile(f.sh_file, read);
    if (!surface.ok()) return CreateError("--sh: " + surface.status().message());
    v1::ShCoefficients& sh = *spec.mutable_spherical_harmonics();
    sh.set_degree(surface->degree());
    const Eigen::VectorXd& c = surface->coefficients();
    for (Eigen::Index k = 0; k < c.size(); ++k) sh.add_coefficients_m(c[k]);
  } else if (!f.points_file.empty()) {
    StatusOr<std::vector<Vec3>> points = ReadPointFile(f.points_file, f.metres_per_unit);
    if (!points.ok()) return CreateError("--points: " + points.status().message());
    v1::PointCloud& pc = *spec.mutable_point_cloud();
    pc.set_degree(f.degree);
    for (const Vec3& p : points.value()) {
      v1::Vector3& v = *pc.add_points_m();
      v.set_x(p.x());
      v.set_y(p.y());
      v.set_z(p.z());
    }
  } else {
    v1::VirtualSandSource& vs = *spec.mutable_virtual_sand();
    vs.set_count(f.virtual_sand);
    vs.set_seed(f.seed);
    for (const std::string& name : f.from) {
      if (!name.empty()) vs.add_source_templates(TemplateName(name));
    }
  }
  v1::ClumpParameters& clump = *spec.mutable_clump();
  clump.set_method(f.method);
  clump.set_protrusion(f.protrusion);
  clump.set_target_volume_deviation(f.target_volume);
  clump.set_target_moment_deviation(f.target_moments);
  clump.set_voxels_per_radius(f.voxels);
  clump.set_d_min(f.d_min);
  clump.set_r_min(f.r_min);
  clump.set_p_max(f.p_max);
  clump.set_max_spheres(f.max_spheres);
  clump.set_seed(f.filling_seed);
  clump.set_mesh_level(f.mesh_level);
  request.set_request_id(f.request_id.empty() ? RandomRequestId() : f.request_id);
  if (!f.job_id.empty()) {
    request.set_job_id(f.job_id.rfind("jobs/", 0) == 0 ? f.job_id : "jobs/" + f.job_id);
  }
  request.set_display_name(f.display_name.empty() ? "template " + f.id : f.display_name);

  auto stub = ConnectTemplates(connection_);
  v1::Job job;
  // Retries of an unanswered call are safe: the request id makes them idempotent.
  grpc::Status s = CallOnFreshChannels(
      connection_, [&](const std::shared_ptr<grpc::Channel>& channel, grpc::ClientContext& ctx) {
        return v1::Templates::NewStub(channel)->CreateTemplate(&ctx, request, &job);
      });
  if (!s.ok()) return ReportRpcError(s);
  if (connection_.json) {
    job.clear_spec();
    std::printf("%s\n", MessageToJsonLine(job).c_str());
  } else {
    std::printf("%s %s (request id %s)\n", job.name().c_str(),
                v1::JobState_Name(job.state()).c_str(), job.request_id().c_str());
  }
  std::fflush(stdout);
  if (!f.watch) return 0;
  v1::Job last;
  const int code = WatchJobUntilDone(connection_, job.name(), 0.0, &last);
  if (code != 0 || connection_.json || last.state() != v1::SUCCEEDED) return code;
  // The templates made, as `templates list` shows them.
  std::vector<v1::ShapeTemplate> made;
  size_t width = 4;
  for (const std::string& name : last.result().template_names()) {
    grpc::ClientContext ctx;
    PrepareContext(ctx, connection_, true);
    v1::GetTemplateRequest get;
    get.set_name(name);
    get.set_view(v1::TEMPLATE_VIEW_BASIC);
    v1::ShapeTemplate t;
    if (grpc::Status g = stub->GetTemplate(&ctx, get, &t); !g.ok()) return ReportRpcError(g);
    width = std::max(width, t.name().size());
    made.push_back(std::move(t));
  }
  PrintTemplateHeader(width);
  for (const v1::ShapeTemplate& t : made) PrintTemplateRow(t, width);
  return 0;
}

int TemplateServiceCommands::Delete() const {
  auto stub = ConnectTemplates(connection_);
  grpc::ClientContext ctx;
  PrepareContext(ctx, connection_, true);
  v1::DeleteTemplateRequest request;
  request.set_name(TemplateName(name_));
  google::protobuf::Empty empty;
  if (grpc::Status s = stub->DeleteTemplate(&ctx, request, &empty); !s.ok())
    return ReportRpcError(s);
  if (connection_.json) {
    std::printf("{\"name\":\"%s\",\"deleted\":true}\n", request.name().c_str());
  } else {
    std::printf("%s deleted\n", request.name().c_str());
  }
  return 0;
}

}  // namespace graindem::client
