// spart/version.hpp
#pragma once

#define SPART_VERSION_MAJOR 0
#define SPART_VERSION_MINOR 1
#define SPART_VERSION_PATCH 0

namespace spart {
inline constexpr const char* version = "0.1.0";
}
