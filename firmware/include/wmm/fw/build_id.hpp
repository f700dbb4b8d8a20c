#pragma once
// The build id the firmware announces in its Hello frame: "<image> <version> <git short rev>".
// Images get WMM_IMAGE_NAME from firmware/CMakeLists.txt and the revision from the generated
// wmm_build_rev.h, which the wmm_build_rev target refreshes at build time.
#include <array>
#include <cstddef>
#include <string_view>

#if defined(WMM_IMAGE_NAME) && !defined(WMM_BUILD_ID)
#include "wmm_build_rev.h"
#define WMM_BUILD_ID WMM_IMAGE_NAME " " WMM_BUILD_REV  // NOLINT(cppcoreguidelines-macro-usage): literal concatenation of build-time macros
#endif

#ifndef WMM_BUILD_ID
#define WMM_BUILD_ID "wmm unknown build"  // NOLINT(cppcoreguidelines-macro-usage): the default the line above overrides
#endif

namespace wmm::fw {

inline std::array<char, 24> build_id() {
  std::array<char, 24> id{};
  constexpr std::string_view s = WMM_BUILD_ID;
  for (std::size_t i = 0; i + 1 < id.size() && i < s.size(); ++i) id[i] = s[i];
  return id;
}

}  // namespace wmm::fw
