#pragma once
// CDR (XCDR1), the wire format of ROS 2 messages on DDS and in rosbag2 files: a 4-byte
// encapsulation header (00 01 00 00 = little endian, 00 00 00 00 = big endian), then the
// fields in declaration order, each primitive aligned to its size (at most 8) counted from the
// byte after the header; strings are a uint32 length (with the NUL) + bytes + NUL; sequences a
// uint32 count + elements; fixed arrays just the elements; structs add no alignment of their own.
//
// One description per message serves both directions: a message type M provides
//   template <class Archive> void fields(Archive& a, M& m) { a(m.first); a(m.second); ... }
// and CdrReader / CdrWriter are the two archives. Hand-written rather than taken from a
// library: Debian ships no stand-alone CDR library (Fast-CDR comes only inside Fast DDS, and
// Cyclone's serializer needs a DDS topic), and bag files are read without a DDS domain.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace intentguide::ros2 {

/// Malformed CDR: names the byte offset (from the start of the buffer, header included) and
/// the field being read.
class CdrError : public std::runtime_error {
 public:
  CdrError(std::size_t offset, const std::string& message)
      : std::runtime_error("byte " + std::to_string(offset) + ": " + message), offset_(offset) {}
  [[nodiscard]] std::size_t offset() const noexcept { return offset_; }

 private:
  std::size_t offset_;
};

template <class T>
concept CdrPrimitive = std::is_arithmetic_v<T>;

class CdrReader {
 public:
  /// Reads the encapsulation header; throws CdrError when it is not plain CDR (LE or BE).
  explicit CdrReader(std::span<const std::uint8_t> bytes);

  template <CdrPrimitive T>
  void operator()(T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      std::uint8_t b = 0;
      (*this)(b);
      if (b > 1) throw CdrError(pos_ - 1, "a bool is " + std::to_string(b) + ", not 0 or 1");
      v = b != 0;
    } else {
      align(sizeof(T));
      need(sizeof(T), "a value");
      std::uint8_t raw[sizeof(T)];
      std::memcpy(raw, bytes_.data() + pos_, sizeof(T));
      if (swap_)
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
      std::memcpy(&v, raw, sizeof(T));
      pos_ += sizeof(T);
    }
  }
  void operator()(std::string& s);
  template <class T>
  void operator()(std::vector<T>& v) {
    std::uint32_t n = 0;
    (*this)(n);
    // Bounded memory: a count the remaining bytes cannot hold is refused before allocating.
    if (n > remaining() / minSize<T>())
      throw CdrError(pos_ - 4, "a sequence of " + std::to_string(n) + " elements in " + std::to_string(remaining()) + " bytes");
    v.resize(n);
    if constexpr (std::is_same_v<T, std::uint8_t>) {
      if (n > 0) std::memcpy(v.data(), bytes_.data() + pos_, n);  // (data() may be null when empty)
      pos_ += n;
    } else {
      for (auto& e : v) (*this)(e);
    }
  }
  template <class T, std::size_t N>
  void operator()(std::array<T, N>& v) {
    for (auto& e : v) (*this)(e);
  }
  template <class M>
  requires(!CdrPrimitive<M>) void operator()(M& m) { fields(*this, m); }

  /// Byte offset of the next field, from the start of the buffer (header included).
  [[nodiscard]] std::size_t offset() const noexcept { return pos_; }
  [[nodiscard]] std::size_t remaining() const noexcept { return bytes_.size() - pos_; }
  [[nodiscard]] bool littleEndian() const noexcept { return little_; }
  /// Throws unless only padding (at most 3 bytes, real writers round the size up to 4) is left.
  void finish() const;

 private:
  template <class T>
  static constexpr std::size_t minSize() {
    if constexpr (std::is_arithmetic_v<T>) return sizeof(T);
    if constexpr (std::is_same_v<T, std::string>) return 4;
    return 1;  // structs: a conservative 1 byte each
  }
  void align(std::size_t n);
  void need(std::size_t n, const char* what) const;

  std::span<const std::uint8_t> bytes_;
  std::size_t pos_{4};
  bool little_{true}, swap_{false};
};

class CdrWriter {
 public:
  /// Starts with the little-endian header (ROS 2 on every platform it runs on).
  CdrWriter();

  template <CdrPrimitive T>
  void operator()(const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      out_.push_back(v ? 1 : 0);
      padding_.push_back(false);
    } else {
      align(sizeof(T));
      if constexpr (std::endian::native != std::endian::little) static_assert(sizeof(T) == 1, "big-endian hosts unsupported");
      const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
      out_.insert(out_.end(), p, p + sizeof(T));
      padding_.insert(padding_.end(), sizeof(T), false);
    }
  }
  void operator()(const std::string& s);
  template <class T>
  void operator()(const std::vector<T>& v) {
    (*this)(static_cast<std::uint32_t>(v.size()));
    for (const auto& e : v) (*this)(e);
  }
  template <class T, std::size_t N>
  void operator()(const std::array<T, N>& v) {
    for (const auto& e : v) (*this)(e);
  }
  template <class M>
  requires(!CdrPrimitive<M>) void operator()(const M& m) {
    fields(*this, const_cast<M&>(m));  // fields() takes M&; the writer only reads through it
  }

  /// The bytes, header included.
  [[nodiscard]] const std::vector<std::uint8_t>& bytes() const noexcept { return out_; }
  /// One flag per byte of bytes(): true where the byte is alignment padding (or the header's
  /// options), which real ROS 2 writers leave unzeroed.
  [[nodiscard]] const std::vector<bool>& padding() const noexcept { return padding_; }

 private:
  void align(std::size_t n);
  std::vector<std::uint8_t> out_;
  std::vector<bool> padding_;
};

/// The message `m` as CDR bytes (header included).
template <class M>
[[nodiscard]] std::vector<std::uint8_t> encode(const M& m) {
  CdrWriter w;
  w(m);
  return w.bytes();
}

/// Decodes `bytes` into `m`; throws CdrError on truncation, a bad header, a non-NUL-terminated
/// string, an impossible sequence count or bytes left over.
template <class M>
void decode(std::span<const std::uint8_t> bytes, M& m) {
  CdrReader r(bytes);
  r(m);
  r.finish();
}

}  // namespace intentguide::ros2
