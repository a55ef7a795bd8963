// spart/version.hpp - the library's version (CMakeLists.txt reads it from here for the package).
#pragma once

#define SPART_VERSION_MAJOR 0
#define SPART_VERSION_MINOR 1
#define SPART_VERSION_PATCH 0

#define SPART_DETAIL_STRINGIZE_(x) #x
#define SPART_DETAIL_STRINGIZE(x) SPART_DETAIL_STRINGIZE_(x)

namespace spart {
/// "MAJOR.MINOR.PATCH", e.g. "0.1.0".
inline constexpr const char* version = SPART_DETAIL_STRINGIZE(SPART_VERSION_MAJOR) "." SPART_DETAIL_STRINGIZE(
    SPART_VERSION_MINOR) "." SPART_DETAIL_STRINGIZE(SPART_VERSION_PATCH);
}  // namespace spart
