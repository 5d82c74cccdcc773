// Virtual sand report: generates N particles from the SH files of a folder (default: the bundled
// NIST sand) and prints the shape descriptors of generated and source particles side by side.
//
//   bench_virtual_sand DIR [--count N] [--seed S]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/shape/nist_sh_file.h"
#include "engine/shape/virtual_sand.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_virtual_sand DIR [--count N] [--seed S]\n");
    return 2;
  }
  graindem::VirtualSandOptions o;
  o.count = 100;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--count")) o.count = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seed")) o.seed = std::strtoull(argv[i + 1], nullptr, 10);
  }
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(argv[1])) {
    if (e.path().extension() == ".dat") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<graindem::ShSurface> sources;
  for (const std::string& f : files) {
    auto s = graindem::ReadNistShFile(f);
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.status().message().c_str());
      return 1;
    }
    sources.push_back(s.value());
  }
  auto sand = graindem::GenerateVirtualSand(sources, o);
  if (!sand.ok()) {
    std::fprintf(stderr, "%s\n", sand.status().message().c_str());
    return 1;
  }
  auto src = graindem::DescribeSet(sources);
  auto gen = graindem::DescribeSet(sand->particles);
  if (!src.ok() || !gen.ok()) return 1;
  std::printf("%zu source particles -> %zu virtual particles (%d non-star-shaped draws rejected), %ld principal components\n",
              sources.size(), sand->particles.size(), sand->rejected, static_cast<long>(sand->components.cols()));
  std::printf("%-12s %22s %22s\n", "descriptor", "source (mean ± sd)", "generated (mean ± sd)");
  auto row = [](const char* name, double ms, double ss, double mg, double sg) {
    std::printf("%-12s %12.3f ± %-7.3f %12.3f ± %-7.3f\n", name, ms, ss, mg, sg);
  };
  row("sphericity", src->mean_sphericity, src->std_sphericity, gen->mean_sphericity, gen->std_sphericity);
  row("elongation", src->mean_elongation, src->std_elongation, gen->mean_elongation, gen->std_elongation);
  row("flatness", src->mean_flatness, src->std_flatness, gen->mean_flatness, gen->std_flatness);
  row("convexity", src->mean_convexity, src->std_convexity, gen->mean_convexity, gen->std_convexity);
  return 0;
}
