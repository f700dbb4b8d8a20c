#pragma once
// Framing: [version u8][type u8][seq u16][payload][crc16 of all before], COBS-stuffed and
// terminated by 0x00. Encoder and decoder use caller-owned fixed buffers; no heap.
#include <array>
#include <cstddef>
#include <cstdint>

#include "wmm/wire/bytes.hpp"
#include "wmm/wire/cobs.hpp"
#include "wmm/wire/crc16.hpp"
#include "wmm/wire/messages.hpp"

namespace wmm::wire {

constexpr std::size_t kHeaderSize = 4;
constexpr std::size_t kCrcSize = 2;
constexpr std::size_t kMaxFrame = kHeaderSize + kMaxPayload + kCrcSize;
// Largest frame on the wire, delimiter included.
constexpr std::size_t kMaxEncoded = cobs_max_encoded(kMaxFrame) + 1;

// Encodes one message into out (at least kMaxEncoded bytes); returns the byte count to send.
template <class M>
constexpr std::size_t encode_frame(const M& msg, std::uint16_t seq, std::uint8_t* out, std::size_t cap,
                                   std::uint8_t version = kWireVersion) {
  std::array<std::uint8_t, kMaxFrame> raw{};
  ByteWriter w(raw.data(), raw.size());
  w.u8(version);
  w.u8(static_cast<std::uint8_t>(type_of<M>()));
  w.u16(seq);
  pack(w, msg);
  const std::uint16_t crc = crc16(raw.data(), w.size());
  w.u16(crc);
  if (!w.ok()) return 0;
  const std::size_t n = cobs_encode(raw.data(), w.size(), out, cap);
  if (n == 0 || n >= cap) return 0;
  out[n] = 0;
  return n + 1;
}

// Why frames were dropped; each counter is one dropped frame (or one overlong run of bytes).
struct DecodeErrors {
  std::uint32_t overflow = 0;      // more bytes than any frame before a delimiter
  std::uint32_t cobs = 0;          // invalid stuffing
  std::uint32_t truncated = 0;     // shorter than header + CRC
  std::uint32_t crc = 0;           // CRC mismatch
  std::uint32_t version = 0;       // unknown format version
  std::uint32_t unknown_type = 0;  // unknown message type
  std::uint32_t length = 0;        // payload size wrong for its type
  std::uint8_t last_version = 0;   // the version byte of the last frame refused for it
  [[nodiscard]] constexpr std::uint32_t total() const {
    return overflow + cobs + truncated + crc + version + unknown_type + length;
  }
};

struct FrameView {
  MsgType type{};
  std::uint16_t seq = 0;
  const std::uint8_t* payload = nullptr;
  std::size_t size = 0;
};

// Byte-at-a-time decoder; resynchronises at every 0x00. Accepts frames of versions
// oldest..kWireVersion (a link: today's only; a log reader: kOldestLogVersion on).
class FrameDecoder {
 public:
  constexpr explicit FrameDecoder(std::uint8_t oldest = kWireVersion) : oldest_(oldest) {}

  // Feeds one received byte; true when it completed a valid frame, then frame() describes it
  // (valid until the next push).
  constexpr bool push(std::uint8_t b) {
    if (b != 0u) {
      if (len_ < buf_.size()) {
        buf_[len_++] = b;
      } else if (!overflowed_) {
        overflowed_ = true;
        ++errors_.overflow;
      }
      return false;
    }
    const bool was_overflowed = overflowed_;
    const std::size_t n = len_;
    len_ = 0;
    overflowed_ = false;
    if (was_overflowed || n == 0) return false;  // an empty frame is just a resync delimiter
    return finish(n);
  }

  [[nodiscard]] constexpr const FrameView& frame() const { return frame_; }
  [[nodiscard]] constexpr const DecodeErrors& errors() const { return errors_; }

 private:
  constexpr bool finish(std::size_t n) {
    std::size_t m = 0;
    if (!cobs_decode(buf_.data(), n, buf_.data(), buf_.size(), m)) {
      ++errors_.cobs;
      return false;
    }
    if (m < kHeaderSize + kCrcSize) {
      ++errors_.truncated;
      return false;
    }
    const std::uint16_t want = static_cast<std::uint16_t>(buf_[m - 2] | (buf_[m - 1] << 8));
    if (crc16(buf_.data(), m - kCrcSize) != want) {
      ++errors_.crc;
      return false;
    }
    if (buf_[0] < oldest_ || buf_[0] > kWireVersion) {
      ++errors_.version;
      errors_.last_version = buf_[0];
      return false;
    }
    const std::size_t expected = payload_size(buf_[1]);
    if (expected == 0) {
      ++errors_.unknown_type;
      return false;
    }
    const std::size_t size = m - kHeaderSize - kCrcSize;
    if (size != expected) {
      ++errors_.length;
      return false;
    }
    frame_.type = static_cast<MsgType>(buf_[1]);
    frame_.seq = static_cast<std::uint16_t>(buf_[2] | (buf_[3] << 8));
    frame_.payload = buf_.data() + kHeaderSize;
    frame_.size = size;
    return true;
  }

  std::uint8_t oldest_;
  std::array<std::uint8_t, cobs_max_encoded(kMaxFrame)> buf_{};
  std::size_t len_ = 0;
  bool overflowed_ = false;
  DecodeErrors errors_{};
  FrameView frame_{};
};

// Unpacks a decoded frame's payload into M; false if the frame is of another type.
template <class M>
constexpr bool decode_payload(const FrameView& f, M& msg) {
  if (f.type != type_of<M>()) return false;
  ByteReader r(f.payload, f.size);
  return unpack(r, msg);
}

// Sequence numbers per direction start at 0 and wrap at 2^16.
enum class SeqVerdict : std::uint8_t { in_order, duplicate, gap };

class SequenceCheck {
 public:
  // Classifies seq; after a gap, expects the successor of seq (the stream goes on from there).
  constexpr SeqVerdict accept(std::uint16_t seq) {
    const std::uint16_t want = next_;
    if (seq == want) {
      next_ = static_cast<std::uint16_t>(seq + 1u);
      started_ = true;
      return SeqVerdict::in_order;
    }
    if (started_ && seq == static_cast<std::uint16_t>(want - 1u)) {
      ++duplicates_;
      return SeqVerdict::duplicate;
    }
    lost_ += static_cast<std::uint16_t>(seq - want);
    ++gaps_;
    last_expected_ = want;
    next_ = static_cast<std::uint16_t>(seq + 1u);
    started_ = true;
    return SeqVerdict::gap;
  }
  [[nodiscard]] constexpr std::uint16_t expected() const { return next_; }
  [[nodiscard]] constexpr std::uint16_t last_expected() const { return last_expected_; }
  [[nodiscard]] constexpr std::uint32_t lost() const { return lost_; }
  [[nodiscard]] constexpr std::uint32_t gaps() const { return gaps_; }
  [[nodiscard]] constexpr std::uint32_t duplicates() const { return duplicates_; }

 private:
  std::uint16_t next_ = 0;
  std::uint16_t last_expected_ = 0;
  bool started_ = false;
  std::uint32_t lost_ = 0, gaps_ = 0, duplicates_ = 0;
};

}  // namespace wmm::wire
