#pragma once
// The build id the firmware announces in its Hello frame (set by firmware/CMakeLists.txt).
#include <array>
#include <cstddef>

#ifndef WMM_BUILD_ID
#define WMM_BUILD_ID "wmm unknown build"
#endif

namespace wmm::fw {

inline std::array<char, 24> build_id() {
  std::array<char, 24> id{};
  constexpr const char* s = WMM_BUILD_ID;
  for (std::size_t i = 0; i + 1 < id.size() && s[i] != '\0'; ++i) id[i] = s[i];
  return id;
}

}  // namespace wmm::fw
