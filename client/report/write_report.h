// The report of one graindem HDF5 file (docs/report.md): it reads the file through the engine's
// readers (campaign, shear result, run file or template library), writes one data file per
// figure (plain columns, SI units, full precision), drives gnuplot (pngcairo and svg terminals)
// on a script it writes, and writes a self-contained index.html with the figures beside it and
// the job's parameters in tables.
#pragma once

#include <string>

#include "engine/core/status.h"

namespace graindem::client::report {

// Writes the report of `h5_path` into `out_dir` (created if missing; files of the same names
// are replaced, others left alone). Returns the path of index.html. The figures are made in a
// temporary folder and moved into `out_dir` only when gnuplot succeeded for all of them.
// NotFound: no file; FailedPrecondition: no gnuplot; InvalidArgument: not a graindem result
// file, unreadable, or a bad output folder; Internal: gnuplot or writing failed.
// With `compare_path` (a second campaign, when `h5_path` is one): the two side by side as well
// (AddCampaignComparison); InvalidArgument when either is not a campaign or their normal
// stresses differ.
StatusOr<std::string> WriteReport(const std::string& h5_path, const std::string& out_dir,
                                  const std::string& compare_path = "");

}  // namespace graindem::client::report
