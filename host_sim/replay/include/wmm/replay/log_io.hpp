#pragma once
// Flight-recorder log files (docs/telemetry.md): the wire format's COBS frames back to back, a
// LogHeader then one LogRecord per control tick (wmm/wire/log.hpp). LogWriter writes them
// (wmm-sim --log, host simulator and PIL); read_log parses a file or a capture of the board's
// USART1 telemetry, keeping every problem with the byte offset where it starts.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "wmm/wire/log.hpp"

namespace wmm::replay {

class LogWriter {
 public:
  // Opens path and writes the header; throws std::runtime_error on failure.
  LogWriter(const std::string& path, const wire::LogHeader& header);
  void write(const wire::LogRecord& r);
  void close();  // throws on a failed write

 private:
  void frame_bytes(const std::uint8_t* p, std::size_t n);
  std::ofstream out_;
  std::string path_;
  std::uint16_t seq_ = 0;
};

// Encodes a header and records into bytes exactly as LogWriter writes them (tests, tools).
std::vector<std::uint8_t> encode_log(const wire::LogHeader& h, const std::vector<wire::LogRecord>& records,
                                     std::uint16_t first_seq = 0);

// A problem found while reading, at the byte offset where its frame starts.
struct LogIssue {
  enum class Kind {
    cobs, truncated_frame, crc, wire_version, unknown_type, length, bad_payload, log_version, overflow,
    unterminated, no_header, duplicate
  } kind;
  std::size_t offset = 0;
  std::string message;
};

// Missing frames: sequence numbers [first_seq, last_seq] (mod 2^16) between two frames that
// arrived, and the ticks [first_tick, last_tick] of records missing there (when both sides
// are records).
struct LogGap {
  std::uint16_t first_seq = 0, last_seq = 0;
  std::uint32_t frames = 0;
  bool ticks_known = false;
  std::uint32_t first_tick = 0, last_tick = 0;
  std::size_t offset = 0;  // byte offset of the frame after the gap
  std::size_t before_record = 0;  // index in records of the first record after the gap
};

struct LogSegment {  // one header and the records that follow it (a reconfiguration starts a new one)
  wire::LogHeader header;
  std::size_t first_record = 0, records = 0;
};

struct LogContents {
  std::size_t bytes = 0;
  std::vector<LogSegment> segments;
  std::vector<wire::LogRecord> records;
  std::vector<std::size_t> record_offsets;
  std::vector<LogIssue> issues;
  std::vector<LogGap> gaps;
  std::uint32_t other_frames = 0;  // valid frames of other message types (status, error, actuator ...)
  std::uint32_t crc_errors = 0, frame_errors = 0;  // frame_errors: every dropped frame, crc included
  // First fatal problem (a header of another log format version): reading stopped there.
  bool refused = false;
  std::string refusal;
};

LogContents parse_log(const std::uint8_t* data, std::size_t n);
// Reads a file; throws std::runtime_error if it cannot be read.
LogContents read_log(const std::string& path);

const char* issue_name(LogIssue::Kind k);

}  // namespace wmm::replay
