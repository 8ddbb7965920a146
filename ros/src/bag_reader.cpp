#include "bag_reader.hpp"

#include <bzlib.h>
#include <fmt/format.h>
#include <roslz4/lz4s.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>

#include "intentguide/core/error.hpp"
#include "intentguide/core/file_io.hpp"

namespace intentguide::rosbridge {
namespace {

constexpr std::uint8_t kMessageData = 0x02, kChunk = 0x05, kConnection = 0x07;
constexpr std::size_t kMaxChunk = (std::size_t{1} << 31) - 1;  // 2 GiB
constexpr std::size_t kMaxHeader = std::size_t{1} << 24;       // 16 MiB: a header holds a few short fields

struct Cursor {
  const std::string& path;
  const std::uint8_t* begin;
  const std::uint8_t* p;
  const std::uint8_t* end;
  std::size_t base;  // offset of `begin` in the file (0 for chunk contents: reported as chunk offsets)

  [[noreturn]] void fail(const std::string& msg) const {
    throw InputError(path, 0, "", fmt::format("byte {}: {} (not a ROS bag 2.0, or truncated)", base + (p - begin), msg));
  }
  std::uint32_t u32() {
    if (end - p < 4) fail("record cut short");
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    p += 4;
    return v;
  }
  const std::uint8_t* take(std::size_t n) {
    if (static_cast<std::size_t>(end - p) < n) fail(fmt::format("record of {} bytes runs past the end", n));
    const std::uint8_t* q = p;
    p += n;
    return q;
  }
};

using Fields = std::map<std::string, std::string>;

Fields parseHeader(Cursor& c, std::uint32_t len) {
  Cursor h{c.path, c.begin, c.take(len), nullptr, c.base};
  h.end = h.p + len;
  Fields f;
  while (h.p < h.end) {
    const std::uint32_t n = h.u32();
    const auto* field = h.take(n);
    const auto* eq = static_cast<const std::uint8_t*>(std::memchr(field, '=', n));
    if (!eq) h.fail("header field without '='");
    f.emplace(std::string(reinterpret_cast<const char*>(field), eq - field),
              std::string(reinterpret_cast<const char*>(eq + 1), field + n - eq - 1));
  }
  return f;
}

std::uint32_t fieldU32(const Cursor& c, const Fields& f, const char* name) {
  auto it = f.find(name);
  if (it == f.end() || it->second.size() != 4) c.fail(fmt::format("record without a 4-byte '{}' field", name));
  std::uint32_t v;
  std::memcpy(&v, it->second.data(), 4);
  return v;
}

// bz2 decompression into memory that grows with what the stream yields (doubling from 64 KiB),
// so that a chunk's stated size alone allocates nothing; true when it yields exactly `size`.
bool bunzip(const std::uint8_t* in, std::uint32_t in_len, std::size_t size, std::vector<std::uint8_t>& out) {
  bz_stream s{};
  if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) return false;
  s.next_in = const_cast<char*>(reinterpret_cast<const char*>(in));
  s.avail_in = in_len;
  std::size_t produced = 0;
  const std::size_t room = std::max<std::size_t>(size, 1);  // one byte more shows a stream longer than stated
  int rc = BZ_OK;
  while (rc == BZ_OK) {
    if (produced == out.size()) {
      if (out.size() >= room + 1) break;
      out.resize(std::min(room + 1, std::max<std::size_t>(2 * out.size(), std::size_t{1} << 16)));
    }
    s.next_out = reinterpret_cast<char*>(out.data() + produced);
    s.avail_out = static_cast<unsigned>(out.size() - produced);
    rc = BZ2_bzDecompress(&s);
    const std::size_t now = out.size() - s.avail_out;
    if (rc == BZ_OK && now == produced && s.avail_in == 0) rc = BZ_UNEXPECTED_EOF;  // cut short
    produced = now;
  }
  BZ2_bzDecompressEnd(&s);
  out.resize(produced);
  return rc == BZ_STREAM_END && produced == size;
}

struct Connection {
  std::string topic, type;
};

struct Walker {
  const std::string& path;
  const std::vector<std::string>& topics;
  std::map<std::uint32_t, Connection> connections;
  std::vector<BagMessage> out;
  std::size_t count{0};

  // The records in [c.p, c.end): a chunk's contents (top_level false) or one top-level record.
  void records(Cursor c, bool top_level) {
    while (c.p < c.end) {
      const Cursor start = c;  // errors about the record's contents name where it starts
      const Fields h = parseHeader(c, c.u32());
      const std::uint32_t data_len = c.u32();
      const auto* data = c.take(data_len);
      record(h, c, start, data, data_len, top_level);
    }
  }
  // One record: its header's fields `h`, its data [data, data + data_len); `c` is just past it,
  // `start` at its start (for the errors).
  void record(const Fields& h, const Cursor& c, const Cursor& start, const std::uint8_t* data, std::uint32_t data_len,
              bool top_level) {
    auto op = h.find("op");
    if (op == h.end() || op->second.size() != 1) c.fail("record without an 'op' field");
    const auto code = static_cast<std::uint8_t>(op->second[0]);
    if (code == kConnection) {
      Cursor d{path, data, data, data + data_len, c.base + static_cast<std::size_t>(data - c.begin)};
      const Fields def = parseHeader(d, data_len);
      Connection conn;
      auto t = h.find("topic");
      if (t == h.end()) c.fail("connection record without a topic");
      conn.topic = t->second;
      auto ty = def.find("type");
      conn.type = ty == def.end() ? "" : ty->second;
      connections[fieldU32(c, h, "conn")] = conn;
    } else if (code == kMessageData) {
      ++count;
      const std::uint32_t id = fieldU32(c, h, "conn");
      auto it = connections.find(id);
      if (it == connections.end()) c.fail(fmt::format("message on unknown connection {}", id));
      if (!topics.empty() && std::find(topics.begin(), topics.end(), it->second.topic) == topics.end()) return;
      auto tf = h.find("time");
      if (tf == h.end() || tf->second.size() != 8) c.fail("message record without an 8-byte time");
      std::uint32_t sec, nsec;
      std::memcpy(&sec, tf->second.data(), 4);
      std::memcpy(&nsec, tf->second.data() + 4, 4);
      out.push_back({it->second.topic, it->second.type, sec + 1e-9 * nsec, count, {data, data + data_len}});
    } else if (code == kChunk && top_level) {
      auto comp = h.find("compression");
      const std::uint32_t size = fieldU32(c, h, "size");
      if (size > kMaxChunk) start.fail("chunk larger than 2 GiB");
      std::vector<std::uint8_t> raw;
      const std::string method = comp == h.end() ? "none" : comp->second;
      if (method == "none") {
        raw.assign(data, data + data_len);
      } else if (method == "bz2") {
        if (!bunzip(data, data_len, size, raw)) start.fail("bz2 chunk does not decompress to its stated size");
      } else if (method == "lz4") {
        // An LZ4 byte yields at most 255 (a match's length continues in 255s): a stated size
        // beyond that is a lie, refused before it is allocated.
        if (size > 256 * std::size_t{data_len} + 64)
          start.fail(fmt::format("lz4 chunk of {} bytes cannot hold the {} it states", data_len, size));
        raw.resize(size);
        unsigned dest = size;
        if (roslz4_buffToBuffDecompress(const_cast<char*>(reinterpret_cast<const char*>(data)), data_len,
                                        reinterpret_cast<char*>(raw.data()), &dest) != ROSLZ4_OK ||
            dest != size)
          start.fail("lz4 chunk does not decompress to its stated size");
      } else {
        start.fail("unknown chunk compression '" + method + "'");
      }
      records(Cursor{path, raw.data(), raw.data(), raw.data() + raw.size(), c.base + static_cast<std::size_t>(data - c.begin)},
              false);
    }
    // Bag header (0x03), index data (0x04) and chunk info (0x06) carry nothing we need.
  }
};

}  // namespace

std::vector<BagMessage> readBag(const std::string& path, const std::vector<std::string>& topics) {
  // Streamed record by record (bags of camera images run to many GiB): the memory is that of
  // one record and the messages kept, and records of no use (index data, chunk info) are
  // skipped unread.
  const std::size_t size = regularFileSize(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  const std::string magic = "#ROSBAG V2.0\n";
  std::string head(magic.size(), '\0');
  in.read(head.data(), static_cast<std::streamsize>(magic.size()));
  if (head != magic) throw InputError(path, 0, "", "not a ROS bag 2.0 (the file does not start with '#ROSBAG V2.0')");
  Walker w{path, topics, {}, {}, 0};
  std::vector<std::uint8_t> rec;
  std::size_t at = magic.size();
  while (at < size) {
    const auto fail = [&](const std::string& msg) {
      throw InputError(path, 0, "", fmt::format("byte {}: {} (not a ROS bag 2.0, or truncated)", at, msg));
    };
    const auto read = [&](std::size_t offset, std::size_t n) {  // the record's bytes [offset, offset + n)
      rec.resize(offset + n);
      in.read(reinterpret_cast<char*>(rec.data() + offset), static_cast<std::streamsize>(n));
      if (static_cast<std::size_t>(in.gcount()) != n) fail("read failed (the file shrank while read?)");
    };
    const auto length = [&](std::size_t offset) {  // a 4-byte length at rec[offset], checked against the file
      if (size - at - offset < 4) fail("record cut short");
      read(offset, 4);
      std::uint32_t n;
      std::memcpy(&n, rec.data() + offset, 4);
      if (n > size - at - offset - 4) fail(fmt::format("record of {} bytes runs past the end", n));
      return std::size_t{n};
    };
    rec.clear();
    const std::size_t header_len = length(0);
    if (header_len > kMaxHeader) fail(fmt::format("record header of {} bytes (at most {})", header_len, kMaxHeader));
    read(4, header_len);
    const std::size_t data_len = length(4 + header_len);
    Cursor c{path, rec.data(), rec.data() + 4, rec.data() + 4 + header_len, at};
    const Fields h = parseHeader(c, static_cast<std::uint32_t>(header_len));
    auto op = h.find("op");
    if (op == h.end() || op->second.size() != 1) c.fail("record without an 'op' field");
    const auto code = static_cast<std::uint8_t>(op->second[0]);
    if (code == kConnection || code == kMessageData || code == kChunk) {
      if (data_len > kMaxChunk) fail("record larger than 2 GiB");
      read(8 + header_len, data_len);  // (rec may move: cursors from here on)
      const Cursor start{path, rec.data(), rec.data(), rec.data() + rec.size(), at};
      const Cursor past{path, rec.data(), rec.data() + rec.size(), rec.data() + rec.size(), at};
      w.record(h, past, start, rec.data() + 8 + header_len, static_cast<std::uint32_t>(data_len), true);
    } else {
      in.seekg(static_cast<std::streamoff>(data_len), std::ios::cur);
    }
    at += 8 + header_len + data_len;
  }
  std::stable_sort(w.out.begin(), w.out.end(), [](const BagMessage& x, const BagMessage& y) { return x.time < y.time; });
  return std::move(w.out);
}

}  // namespace intentguide::rosbridge
