// Build-time helper of `spart bench`: writes the fixed-size model headers of the benchmark's
// URDF models (the `spart` command cannot: it contains the benchmark that includes them).
//   spart_bench_codegen MODEL NAME OUTPUT   (the default mass-property check)
#include "spart/io/codegen.hpp"
#include "spart/io/load.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: spart_bench_codegen MODEL NAME OUTPUT\n");
    return 2;
  }
  spart::io::UrdfOptions options;
  const auto loaded = spart::io::load_model_file(argv[1], options);
  if (!loaded.ok()) {
    std::fprintf(stderr, "spart_bench_codegen: %s\n", loaded.error.c_str());
    return 1;
  }
  const auto header = spart::io::generate_model_header(loaded.value, argv[2], std::filesystem::path(argv[1]).filename().string());
  if (!header.ok()) {
    std::fprintf(stderr, "spart_bench_codegen: %s: %s\n", argv[1], header.error.c_str());
    return 1;
  }
  std::ofstream out(argv[3], std::ios::binary);
  out << header.value;
  if (!out.flush()) {
    std::fprintf(stderr, "spart_bench_codegen: %s: cannot write\n", argv[3]);
    return 1;
  }
  return 0;
}
