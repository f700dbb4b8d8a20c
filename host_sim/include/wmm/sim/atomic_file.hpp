#pragma once
// Result files that never look complete when they are not (issue 8): every program of host_sim
// writes an output under NAME.part and renames it to NAME only once it is whole, so a run that
// fails or is killed midway leaves either no NAME or the previous complete one, never a partial.
// The rename replaces NAME in one step (POSIX rename() within a folder).
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

namespace wmm::sim {

// One output under way: write() it or open temp_path() to stream into, then commit(). Destroyed without commit() (an
// exception, an error return) it removes the .part file.
class PendingFile {
 public:
  explicit PendingFile(std::filesystem::path final_path)
      : final_(std::move(final_path)), temp_(final_.string() + ".part") {}
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;
  ~PendingFile() {
    if (committed_) return;
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }

  [[nodiscard]] const std::filesystem::path& path() const { return final_; }
  [[nodiscard]] const std::filesystem::path& temp_path() const { return temp_; }

  // Writes the whole of NAME.part (not yet NAME) through fill(std::ostream&); throws
  // std::runtime_error naming NAME if it cannot be opened or written.
  template <class Fill>
  void stream(Fill&& fill) const {
    std::ofstream o(temp_, std::ios::binary | std::ios::trunc);
    if (!o) throw std::runtime_error(final_.string() + ": cannot open " + temp_.string() + " for writing");
    fill(static_cast<std::ostream&>(o));
    o.close();
    if (!o) throw std::runtime_error(final_.string() + ": write failed");
  }
  void write(std::string_view text) const {
    stream([text](std::ostream& o) { o.write(text.data(), static_cast<std::streamsize>(text.size())); });
  }

  // Renames NAME.part to NAME; throws std::runtime_error naming NAME if it cannot.
  void commit() {
    std::error_code ec;
    std::filesystem::rename(temp_, final_, ec);
    if (ec) throw std::runtime_error(final_.string() + ": cannot rename " + temp_.string() + " to it: " + ec.message());
    committed_ = true;
  }

 private:
  std::filesystem::path final_, temp_;
  bool committed_ = false;
};

// Writes `text` as the whole of `path` (via path.part); throws std::runtime_error naming the file.
inline void write_file_atomically(const std::filesystem::path& path, std::string_view text) {
  PendingFile f(path);
  f.write(text);
  f.commit();
}

// The same, the content streamed by fill(std::ostream&).
template <class Fill>
void stream_file_atomically(const std::filesystem::path& path, Fill&& fill) {
  PendingFile f(path);
  f.stream(std::forward<Fill>(fill));
  f.commit();
}

}  // namespace wmm::sim
