// Test support: the clone's absolute paths. They are compiled into support/paths.cpp alone
// (tests/CMakeLists.txt), so that no other translation unit depends on where the clone is and
// the compiler cache serves its object to every clone (docs/testing.md, "The compiler cache").
#pragma once

#include <string>

namespace spart::test {

/// tests/data: the models and the copies of SPART's reference files.
std::string data_dir();
/// The repository's root.
std::string source_dir();

}  // namespace spart::test
