// `graindem templates from-ct SCAN …`: µCT volume → separated particles → SH templates.
//   graindem templates from-ct scan.tif --voxel-size 32.65e-6 --threshold otsu -o library.h5
// SCAN is a multi-page TIFF, a folder of numbered TIFF slices, a raw header (*.hdr) or an HDF5
// file (*.h5, dataset given by --dataset). Prints the scan, the threshold, how many particles
// were found and discarded (and why), a table of the kept ones and the time of each stage.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "client/filling_flags.h"
#include "engine/imaging/ct_pipeline.h"
#include "engine/imaging/volume_io.h"

namespace graindem::client {

struct CtCommandOptions {
  std::string input;
  std::string output;
  std::string threshold = "otsu";  // "otsu" or a grey value
  std::string format = "auto";     // auto, tiff, raw, hdf5
  imaging::VolumeReadOptions read;
  imaging::CtPipelineOptions pipeline;
  bool progress = true;
};

// Exit code: 0 written, 2 bad input or no particle left, 3 input not found, 1 other.
// Nothing is written unless every stage succeeded (the library goes to OUTPUT.tmp first).
int RunFromCt(CtCommandOptions options, std::FILE* out);

// Registers `from-ct` under the `templates` subcommand.
class CtCommand {
 public:
  explicit CtCommand(CLI::App& templates);
  CtCommand(const CtCommand&) = delete;
  CtCommand& operator=(const CtCommand&) = delete;

  bool Selected() const;
  int Run() const;

 private:
  CLI::App* app_ = nullptr;
  CtCommandOptions options_;
  FillingFlags filling_;
};

}  // namespace graindem::client
