// `graindem templates …`: builds a shape-template library from real particles and shows one,
// offline:
//   graindem templates build DIR_OR_FILES… --dmin D --rmin R --pmax P -o library.h5
//   graindem templates show library.h5
// Inputs are NIST/VCCTL coefficient files (*.dat, `n m Re Im`) or point clouds (*.xyz,
// `x y z` per line, fitted by least squares); folders are searched for both, in name order.
// And the template library of graindemd (the Templates service,
// proto/graindem/v1/templates.proto), with the connection flags and exit codes of the other
// service commands (client/service_commands.h):
//   graindem templates list [--full] [--page-size N]
//   graindem templates get NAME
//   graindem templates create --id ID (--sh FILE.dat | --points FILE.xyz | --virtual-sand N) …
//       [--watch]
//   graindem templates delete NAME
// `create` reads the files here and sends the coefficients or points in the request.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "client/ct_command.h"
#include "client/service_commands.h"
#include "engine/shape/shape_template.h"

namespace graindem::client {

struct TemplatesBuildOptions {
  std::vector<std::string> inputs;
  std::string output;
  ShapeTemplateOptions shape;
  int sh_degree = 15;
  double metres_per_unit = 1e-3;  // length unit of the input files
  int limit = 0;                  // 0: every input file
  bool progress = true;
};

// Builds every template, writes the library and prints a Table-1-like table to `out`.
// Returns the process exit code: 0 all built, 1 some inputs failed (the rest are written),
// 2 bad arguments or nothing built, 3 an input path does not exist.
int BuildTemplates(const TemplatesBuildOptions& options, std::FILE* out);

// Prints the table of an existing library. Exit code as above.
int ShowTemplateLibrary(const std::string& path, std::FILE* out);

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
  double d_min = 0, r_min = 0, p_max = 0;
  int max_spheres = 0;
  std::uint64_t filling_seed = 0;
  int mesh_level = 0;
  std::string request_id, job_id, display_name;
  bool watch = false;
};

// "templates/{id}" from "{id}" or "templates/{id}".
std::string TemplateName(const std::string& given);

// Registers the `templates` subcommand on `app`. After parsing, if `Selected()`, `Run()`
// executes it and returns the exit code.
class TemplatesCommand {
 public:
  explicit TemplatesCommand(CLI::App& app);
  TemplatesCommand(const TemplatesCommand&) = delete;
  TemplatesCommand& operator=(const TemplatesCommand&) = delete;

  bool Selected() const;
  int Run() const;

 private:
  CLI::App* templates_ = nullptr;
  CLI::App* build_ = nullptr;
  CLI::App* show_ = nullptr;
  TemplatesBuildOptions build_options_;
  std::string order_ = "random";
  std::string show_path_;
  std::unique_ptr<CtCommand> from_ct_;  // templates from-ct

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
