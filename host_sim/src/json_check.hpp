#pragma once
// The strict JSON readers' shared checks (scenario, faults, robot files): a JSON value with its
// pointer, so every complaint reads "FILE: /json/pointer: problem" (a ScenarioError).
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "wmm/sim/scenario.hpp"

namespace wmm::sim::json_check {

using nlohmann::json;

inline std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A JSON value with its pointer, so every complaint can say where it is.
class Node {
 public:
  Node(const json& j, std::string path, const std::string& file) : j_(j), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const std::string& problem) const {
    throw ScenarioError(file_ + ": " + (path_.empty() ? "/" : path_) + ": " + problem);
  }

  // An object whose keys must all be in `allowed`.
  void expect_object(std::initializer_list<const char*> allowed) const {
    if (!j_.is_object()) fail("must be an object");
    for (const auto& [key, value] : j_.items()) {
      bool known = false;
      for (const char* a : allowed) known = known || key == a;
      if (!known) Node(value, path_ + "/" + key, file_).fail("unknown key");
    }
  }

  [[nodiscard]] bool has(const char* key) const { return j_.contains(key); }

  [[nodiscard]] Node at(const char* key) const {
    if (!j_.contains(key)) Node(j_, path_ + "/" + key, file_).fail("required key missing");
    return Node(j_.at(key), path_ + "/" + key, file_);
  }

  [[nodiscard]] Node at(std::size_t i) const { return Node(j_.at(i), path_ + "/" + std::to_string(i), file_); }

  [[nodiscard]] std::string string() const {
    if (!j_.is_string()) fail("must be a string");
    return j_.get<std::string>();
  }

  [[nodiscard]] bool boolean() const {
    if (!j_.is_boolean()) fail("must be true or false");
    return j_.get<bool>();
  }

  [[nodiscard]] double number() const {
    if (!j_.is_number()) fail("must be a number");
    const double v = j_.get<double>();
    if (!std::isfinite(v)) fail("must be finite");
    return v;
  }

  [[nodiscard]] double positive() const {
    const double v = number();
    if (!(v > 0)) fail("must be > 0 (is " + fmt(v) + ")");
    return v;
  }

  [[nodiscard]] double non_negative() const {
    const double v = number();
    if (!(v >= 0)) fail("must be >= 0 (is " + fmt(v) + ")");
    return v;
  }

  // A whole number in [0, max] (JSON integer; 3.0 is accepted, 3.5 is not).
  [[nodiscard]] std::uint64_t whole(double max) const {
    const double v = number();
    if (!(v >= 0) || v != std::floor(v)) fail("must be a whole number >= 0 (is " + fmt(v) + ")");
    if (v > max) fail("must be <= " + fmt(max) + " (is " + fmt(v) + ")");
    if (j_.is_number_unsigned()) return j_.get<std::uint64_t>();
    return static_cast<std::uint64_t>(v);
  }

  // An array of exactly n elements.
  [[nodiscard]] std::size_t array(std::size_t n) const {
    if (!j_.is_array()) fail("must be an array");
    if (n != 0 && j_.size() != n) fail("must have " + std::to_string(n) + " elements (has " + std::to_string(j_.size()) + ")");
    return j_.size();
  }

  template <std::size_t N, class Check>
  [[nodiscard]] std::array<double, N> numbers(Check check) const {
    (void)array(N);
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = check(at(i));
    return out;
  }

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const json& raw() const { return j_; }

 private:
  const json& j_;
  std::string path_;
  const std::string& file_;
};

inline double positive(const Node& n) { return n.positive(); }
inline double non_negative(const Node& n) { return n.non_negative(); }
inline double any_number(const Node& n) { return n.number(); }

// Parses text; a syntax error names the file and the pointer of where it happened.
[[nodiscard]] json parse_json(const std::string& text, const std::string& file);
// The whole file; ScenarioError "PATH: cannot open the file" if it cannot be read.
[[nodiscard]] std::string read_text(const std::string& path);

}  // namespace wmm::sim::json_check
