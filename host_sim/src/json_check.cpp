// parse_json and read_text of json_check.hpp.
#include "json_check.hpp"

#include <fstream>
#include <vector>

namespace wmm::sim::json_check {
namespace {

// Replays the text through a SAX pass that tracks the key path, to say where a parse failed.
class ErrorLocator : public nlohmann::json_sax<json> {
 public:
  std::string path;

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return push(false); }
  bool key(string_t& k) override {
    stack_.back().key = k;
    return true;
  }
  bool end_object() override { return pop(); }
  bool start_array(std::size_t) override { return push(true); }
  bool end_array() override { return pop(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    for (const Frame& f : stack_) path += "/" + (f.array ? std::to_string(f.count) : f.key);
    return false;
  }

 private:
  struct Frame {
    bool array = false;
    std::size_t count = 0;
    std::string key;
  };
  bool value() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().count;
    return true;
  }
  bool push(bool array) {
    stack_.push_back({array, 0, ""});
    return true;
  }
  bool pop() {
    stack_.pop_back();
    return value();
  }
  std::vector<Frame> stack_;
};

}  // namespace

json parse_json(const std::string& text, const std::string& file) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    ErrorLocator where;
    (void)json::sax_parse(text, &where);
    const std::string at = where.path.empty() ? "" : where.path + ": ";
    // Out-of-range numbers (1e999) are the only way JSON text spells a non-finite value.
    const bool overflow = dynamic_cast<const json::out_of_range*>(&e) != nullptr;
    throw ScenarioError(file + ": " + at + (overflow ? "must be finite: " : "invalid JSON: ") + e.what());
  }
}


std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace wmm::sim::json_check
