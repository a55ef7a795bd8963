// The `spart` program's absolute path, compiled into this file alone (tests/support/paths.hpp
// says why).
#include <string>

namespace spart::test::cli {

std::string program_path() { return SPART_CLI; }

}  // namespace spart::test::cli
