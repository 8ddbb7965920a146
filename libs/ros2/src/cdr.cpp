#include "intentguide/ros2/cdr.hpp"

namespace intentguide::ros2 {

CdrReader::CdrReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {
  if (bytes.size() < 4) throw CdrError(0, "shorter than the 4-byte encapsulation header");
  if (bytes[0] != 0 || (bytes[1] != 0 && bytes[1] != 1))
    throw CdrError(0, "encapsulation " + std::to_string(bytes[0]) + " " + std::to_string(bytes[1]) +
                          " is not plain CDR (00 00 big endian, 00 01 little endian)");
  little_ = bytes[1] == 1;
  swap_ = little_ != (std::endian::native == std::endian::little);
}

void CdrReader::align(std::size_t n) {
  const std::size_t body = pos_ - 4;
  const std::size_t pad = (n - body % n) % n;
  need(pad, "alignment padding");
  pos_ += pad;
}

void CdrReader::need(std::size_t n, const char* what) const {
  if (n > remaining())
    throw CdrError(pos_, std::string("truncated: ") + what + " needs " + std::to_string(n) + " bytes, " +
                             std::to_string(remaining()) + " left");
}

void CdrReader::operator()(std::string& s) {
  std::uint32_t n = 0;
  (*this)(n);
  if (n == 0) {  // not written by ROS 2 (which always counts the NUL), but valid CDR for ""
    s.clear();
    return;
  }
  need(n, "a string");
  if (bytes_[pos_ + n - 1] != 0) throw CdrError(pos_ + n - 1, "a string of " + std::to_string(n) + " bytes does not end in NUL");
  s.assign(reinterpret_cast<const char*>(bytes_.data() + pos_), n - 1);
  pos_ += n;
}

void CdrReader::finish() const {
  if (remaining() > 3) throw CdrError(pos_, std::to_string(remaining()) + " bytes left after the message");
}

CdrWriter::CdrWriter() : out_{0x00, 0x01, 0x00, 0x00}, padding_{false, false, true, true} {}

void CdrWriter::align(std::size_t n) {
  const std::size_t body = out_.size() - 4;
  const std::size_t pad = (n - body % n) % n;
  out_.insert(out_.end(), pad, 0);
  padding_.insert(padding_.end(), pad, true);
}

void CdrWriter::operator()(const std::string& s) {
  (*this)(static_cast<std::uint32_t>(s.size() + 1));
  out_.insert(out_.end(), s.begin(), s.end());
  out_.push_back(0);
  padding_.insert(padding_.end(), s.size() + 1, false);
}

}  // namespace intentguide::ros2
