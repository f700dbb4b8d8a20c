// Deliberately bad code: the lint tests expect tools/lint to reject it (tests/lint/CMakeLists.txt).
// Never built; not part of the linted sources.
#include <string>
#include <utility>

int out_of_bounds() {
  int a[3] = {1, 2, 3};
  return a[3];  // cppcheck: arrayIndexOutOfBounds; clang-tidy: cppcoreguidelines-avoid-c-arrays
}

std::size_t use_after_move(std::string s) {
  std::string t = std::move(s);
  return s.size() + t.size();  // clang-tidy: bugprone-use-after-move
}
