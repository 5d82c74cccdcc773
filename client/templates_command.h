// `graindem templates …`: builds a shape-template library from real particles and shows one,
// offline:
//   graindem templates build DIR_OR_FILES… [--method optimized|paper] [--max-spheres N] -o library.h5
//   graindem templates show library.h5
// Inputs are NIST/VCCTL coefficient files (*.dat, `n m Re Im`) or point clouds (*.xyz,
// `x y z` per line, fitted by least squares); folders are searched for both, in name order.
// (No gRPC here: the engine-only build tests these. The server's library — templates list, get,
// create, delete — is client/templates_service_commands.h.)
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "client/ct_command.h"
#include "client/filling_flags.h"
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

// Builds every template (BuildTemplateLibrary, as graindemd's template jobs do), writes the
// library atomically and prints a Table-1-like table to `out`.
// Returns the process exit code: 0 all built, 1 some inputs failed (the rest are written),
// 2 bad arguments or nothing built, 3 an input path does not exist.
int BuildTemplates(const TemplatesBuildOptions& options, std::FILE* out);

// Prints the table of an existing library. Exit code as above.
int ShowTemplateLibrary(const std::string& path, std::FILE* out);

// `x y z` per line (blank lines and `#` comments skipped), scaled to metres.
StatusOr<std::vector<Vec3>> ReadPointFile(const std::string& path, double metres_per_unit);

// Registers the `templates` subcommand on `app`. After parsing, if `Selected()`, `Run()`
// executes it and returns the exit code.
class TemplatesCommand {
 public:
  explicit TemplatesCommand(CLI::App& app);
  TemplatesCommand(const TemplatesCommand&) = delete;
  TemplatesCommand& operator=(const TemplatesCommand&) = delete;

  bool Selected() const;
  int Run() const;
  // The `templates` subcommand, for TemplateServiceCommands to add its commands to.
  CLI::App* subcommand() const { return templates_; }

 private:
  CLI::App* templates_ = nullptr;
  CLI::App* build_ = nullptr;
  CLI::App* show_ = nullptr;
  TemplatesBuildOptions build_options_;
  FillingFlags filling_;
  std::string show_path_;
  std::unique_ptr<CtCommand> from_ct_;  // templates from-ct

};

}  // namespace graindem::client
