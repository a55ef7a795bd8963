#include "paths.hpp"

namespace spart::test {

std::string data_dir() { return SPART_TEST_DATA_DIR; }
std::string source_dir() { return SPART_SOURCE_DIR; }

}  // namespace spart::test
