// `graindem templates list | get | create | delete`: the template library of graindemd (the
// Templates service, proto/graindem/v1/templates.proto), with the connection flags and exit codes
// of the other service commands (client/service_commands.h):
//   graindem templates list [--full] [--page-size N]
//   graindem templates get NAME
//   graindem templates create --id ID (--sh FILE.dat | --points FILE.xyz | --virtual-sand N) …
//       [--watch]
//   graindem templates delete NAME
// `create` reads the files here and sends the coefficients or points in the request.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "client/service_commands.h"

namespace graindem::client {

// The flags of `templates create`. Zero / empty values leave the server's defaults
// (CreateTemplateRequest, proto/graindem/v1/jobs.proto).
struct TemplatesCreateFlags {
  std::string id;
  std::string sh_file;      // --sh: NIST/VCCTL coefficient file
  std::string points_file;  // --points: `x y z` per line
  int virtual_sand = 0;     // --virtual-sand N
  std::vector<std::string> from;  // source templates of virtual sand
  std::uint64_t seed = 0;         // of the virtual sand
  double metres_per_unit = 1e-3;  // --length-unit of the files
  int degree = 0;                 // 0: 15
  std::string method;        // "optimized" | "paper"; empty: the server's default (optimized)
  double d_min = 0, r_min = 0, p_max = 0;
  int max_spheres = 0;
  double protrusion = 0, target_volume = 0, target_moments = 0;
  int voxels = 0;
  std::uint64_t filling_seed = 0;
  int mesh_level = 0;
  std::string request_id, job_id, display_name;
  bool watch = false;
};

// "templates/{id}" from "{id}" or "templates/{id}".
std::string TemplateName(const std::string& given);

class TemplateServiceCommands {
 public:
  // Adds list, get, create and delete to the `templates` subcommand.
  explicit TemplateServiceCommands(CLI::App* templates);
  TemplateServiceCommands(const TemplateServiceCommands&) = delete;
  TemplateServiceCommands& operator=(const TemplateServiceCommands&) = delete;

  bool Selected() const;
  int Run() const;

 private:
  int List() const;
  int Get() const;
  int Create() const;
  int Delete() const;
  ConnectionOptions connection_;
  CLI::App* list_ = nullptr;
  CLI::App* get_ = nullptr;
  CLI::App* create_ = nullptr;
  CLI::App* delete_ = nullptr;
  bool list_full_ = false;
  int list_page_size_ = 100;
  std::string name_;
  TemplatesCreateFlags create_flags_;
  CLI::Option* length_unit_option_ = nullptr;
  CLI::Option* degree_option_ = nullptr;
};

}  // namespace graindem::client
