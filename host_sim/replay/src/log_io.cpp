#include "wmm/replay/log_io.hpp"

#include <array>
#include <iterator>
#include <stdexcept>

#include "wmm/wire/frame.hpp"

namespace wmm::replay {

namespace {

template <class M>
std::size_t encode(const M& m, std::uint16_t seq, std::array<std::uint8_t, wire::kMaxEncoded>& buf) {
  const std::size_t n = wire::encode_frame(m, seq, buf.data(), buf.size());
  if (n == 0) throw std::logic_error("log frame does not fit the wire format");
  return n;
}

std::string at(std::size_t offset) { return "at byte offset " + std::to_string(offset); }

}  // namespace

LogWriter::LogWriter(const std::string& path, const wire::LogHeader& header) : path_(path) {
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  std::array<std::uint8_t, wire::kMaxEncoded> buf{};
  frame_bytes(buf.data(), encode(header, seq_++, buf));
}

void LogWriter::write(const wire::LogRecord& r) {
  std::array<std::uint8_t, wire::kMaxEncoded> buf{};
  frame_bytes(buf.data(), encode(r, seq_++, buf));
}

void LogWriter::frame_bytes(const std::uint8_t* p, std::size_t n) {
  out_.write(reinterpret_cast<const char*>(p), static_cast<std::streamsize>(n));
}

void LogWriter::close() {
  out_.close();
  if (!out_) throw std::runtime_error(path_ + ": write failed");
}

std::vector<std::uint8_t> encode_log(const wire::LogHeader& h, const std::vector<wire::LogRecord>& records,
                                     std::uint16_t first_seq) {
  std::vector<std::uint8_t> out;
  std::array<std::uint8_t, wire::kMaxEncoded> buf{};
  std::uint16_t seq = first_seq;
  std::size_t n = encode(h, seq++, buf);
  out.insert(out.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  for (const auto& r : records) {
    n = encode(r, seq++, buf);
    out.insert(out.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  }
  return out;
}

const char* issue_name(LogIssue::Kind k) {
  switch (k) {
    case LogIssue::Kind::cobs: return "cobs";
    case LogIssue::Kind::truncated_frame: return "truncated frame";
    case LogIssue::Kind::crc: return "crc";
    case LogIssue::Kind::wire_version: return "wire version";
    case LogIssue::Kind::unknown_type: return "unknown type";
    case LogIssue::Kind::length: return "length";
    case LogIssue::Kind::bad_payload: return "bad payload";
    case LogIssue::Kind::log_version: return "log version";
    case LogIssue::Kind::overflow: return "overflow";
    case LogIssue::Kind::unterminated: return "unterminated";
    case LogIssue::Kind::no_header: return "record before any header";
    case LogIssue::Kind::duplicate: return "duplicate";
  }
  return "?";
}

namespace {

class Parser {
 public:
  explicit Parser(LogContents& c) : c_(c) {}

  void frame(const std::uint8_t* p, std::size_t len, std::size_t off) {
    using K = LogIssue::Kind;
    if (c_.refused || len == 0) return;
    if (len > buf_.size()) return issue(K::overflow, off, "frame of " + std::to_string(len) + " bytes " + at(off) +
                                                            " is longer than any frame of the wire format (" +
                                                            std::to_string(buf_.size()) + ")");
    std::size_t m = 0;
    if (!wire::cobs_decode(p, len, buf_.data(), buf_.size(), m)) return issue(K::cobs, off, "invalid COBS stuffing " + at(off));
    if (m < wire::kHeaderSize + wire::kCrcSize) {
      return issue(K::truncated_frame, off, "frame " + at(off) + " has " + std::to_string(m) + " bytes, fewer than header + CRC");
    }
    const std::uint16_t want = static_cast<std::uint16_t>(buf_[m - 2] | (buf_[m - 1] << 8));
    if (wire::crc16(buf_.data(), m - wire::kCrcSize) != want) {
      ++c_.crc_errors;
      return issue(K::crc, off, "CRC mismatch in the frame " + at(off));
    }
    if (buf_[0] < wire::kOldestLogVersion || buf_[0] > wire::kWireVersion) {
      return issue(K::wire_version, off, "frame " + at(off) + " is wire format version " + std::to_string(buf_[0]) +
                                             "; this reader knows versions " + std::to_string(wire::kOldestLogVersion) +
                                             " to " + std::to_string(wire::kWireVersion));
    }
    const std::uint8_t type = buf_[1];
    const std::size_t size = m - wire::kHeaderSize - wire::kCrcSize;
    const std::uint8_t* payload = buf_.data() + wire::kHeaderSize;
    if (type == static_cast<std::uint8_t>(wire::MsgType::log_header) && size >= 1 && payload[0] != wire::kLogFormatVersion) {
      c_.refused = true;
      c_.refusal = "log header " + at(off) + " is log format version " + std::to_string(payload[0]) +
                   "; this program reads log format version " + std::to_string(wire::kLogFormatVersion) +
                   " only (re-decode the log with a matching wmm-replay)";
      return issue(K::log_version, off, c_.refusal);
    }
    const std::size_t expected = wire::payload_size(type);
    if (expected == 0) return issue(K::unknown_type, off, "unknown message type " + std::to_string(type) + " " + at(off));
    if (size != expected) {
      return issue(K::length, off, "message type " + std::to_string(type) + " " + at(off) + " has a payload of " +
                                       std::to_string(size) + " bytes, expected " + std::to_string(expected));
    }
    const std::uint16_t seq = static_cast<std::uint16_t>(buf_[2] | (buf_[3] << 8));
    if (have_seq_) {
      const std::uint16_t next = static_cast<std::uint16_t>(last_seq_ + 1u);
      if (seq == last_seq_) return issue(K::duplicate, off, "duplicate frame (seq " + std::to_string(seq) + ") " + at(off));
      if (seq != next) {
        LogGap g;
        g.first_seq = next;
        g.last_seq = static_cast<std::uint16_t>(seq - 1u);
        g.frames = static_cast<std::uint16_t>(seq - next);
        g.offset = off;
        g.before_record = c_.records.size();
        c_.gaps.push_back(g);
        gap_pending_ = true;
      }
    }
    have_seq_ = true;
    last_seq_ = seq;
    wire::FrameView f{static_cast<wire::MsgType>(type), seq, payload, size};
    if (f.type == wire::MsgType::log_header) {
      wire::LogHeader h;
      if (!wire::decode_payload(f, h)) return issue(K::bad_payload, off, "log header " + at(off) + " holds an invalid config encoding");
      c_.segments.push_back({h, c_.records.size(), 0});
      have_record_ = false;
      gap_pending_ = false;
      return;
    }
    if (f.type == wire::MsgType::log_record) {
      wire::LogRecord r;
      if (!wire::decode_payload(f, r)) return issue(K::bad_payload, off, "log record " + at(off) + " does not decode");
      if (c_.segments.empty()) {
        if (!warned_no_header_) issue(K::no_header, off, "log records before any log header (first " + at(off) + "): not replayable");
        warned_no_header_ = true;
        return;
      }
      if (have_record_ && r.tick != last_tick_ + 1u) {
        if (!gap_pending_) {  // the writer skipped ticks without losing frames
          LogGap g;
          g.first_seq = g.last_seq = seq;
          g.offset = off;
          g.before_record = c_.records.size();
          c_.gaps.push_back(g);
        }
        LogGap& g = c_.gaps.back();
        g.ticks_known = true;
        g.first_tick = last_tick_ + 1u;
        g.last_tick = r.tick - 1u;
      }
      gap_pending_ = false;
      have_record_ = true;
      last_tick_ = r.tick;
      c_.records.push_back(r);
      c_.record_offsets.push_back(off);
      ++c_.segments.back().records;
      return;
    }
    ++c_.other_frames;
  }

 private:
  void issue(LogIssue::Kind k, std::size_t off, std::string msg) {
    if (k != LogIssue::Kind::log_version && k != LogIssue::Kind::no_header) ++c_.frame_errors;
    if (c_.issues.size() < 1000) c_.issues.push_back({k, off, std::move(msg)});
  }

  LogContents& c_;
  std::array<std::uint8_t, wire::cobs_max_encoded(wire::kMaxFrame)> buf_{};
  bool have_seq_ = false, have_record_ = false, gap_pending_ = false, warned_no_header_ = false;
  std::uint16_t last_seq_ = 0;
  std::uint32_t last_tick_ = 0;
};

}  // namespace

LogContents parse_log(const std::uint8_t* data, std::size_t n) {
  LogContents c;
  c.bytes = n;
  Parser p(c);
  std::size_t start = 0;
  for (std::size_t i = 0; i < n && !c.refused; ++i) {
    if (data[i] != 0u) continue;
    p.frame(data + start, i - start, start);
    start = i + 1;
  }
  if (!c.refused && start < n) {
    c.issues.push_back({LogIssue::Kind::unterminated, start,
                        "log truncated: " + std::to_string(n - start) + " bytes " + at(start) +
                            " end without a frame delimiter (an incomplete last frame)"});
    ++c.frame_errors;
  }
  return c;
}

LogContents read_log(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(path + ": read failed");
  return parse_log(bytes.data(), bytes.size());
}

}  // namespace wmm::replay
