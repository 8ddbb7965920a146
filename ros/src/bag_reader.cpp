#include "bag_reader.hpp"

#include <bzlib.h>
#include <fmt/format.h>
#include <roslz4/lz4s.h>

#include <algorithm>
#include <cstring>
#include <map>

#include "intentguide/core/error.hpp"
#include "intentguide/core/file_io.hpp"

namespace intentguide::rosbridge {
namespace {

constexpr std::uint8_t kMessageData = 0x02, kChunk = 0x05, kConnection = 0x07;
constexpr std::size_t kMaxChunk = std::size_t{1} << 31;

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

struct Connection {
  std::string topic, type;
};

struct Walker {
  const std::string& path;
  const std::vector<std::string>& topics;
  std::map<std::uint32_t, Connection> connections;
  std::vector<BagMessage> out;
  std::size_t count{0};

  void records(Cursor c, bool top_level) {
    while (c.p < c.end) {
      const Fields h = parseHeader(c, c.u32());
      const std::uint32_t data_len = c.u32();
      const auto* data = c.take(data_len);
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
        if (!topics.empty() && std::find(topics.begin(), topics.end(), it->second.topic) == topics.end()) continue;
        auto tf = h.find("time");
        if (tf == h.end() || tf->second.size() != 8) c.fail("message record without an 8-byte time");
        std::uint32_t sec, nsec;
        std::memcpy(&sec, tf->second.data(), 4);
        std::memcpy(&nsec, tf->second.data() + 4, 4);
        out.push_back({it->second.topic, it->second.type, sec + 1e-9 * nsec, count, {data, data + data_len}});
      } else if (code == kChunk && top_level) {
        auto comp = h.find("compression");
        const std::uint32_t size = fieldU32(c, h, "size");
        if (size > kMaxChunk) c.fail("chunk larger than 2 GiB");
        std::vector<std::uint8_t> raw;
        const std::string method = comp == h.end() ? "none" : comp->second;
        if (method == "none") {
          raw.assign(data, data + data_len);
        } else if (method == "bz2") {
          raw.resize(size);
          unsigned dest = size;
          if (BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(raw.data()), &dest,
                                         const_cast<char*>(reinterpret_cast<const char*>(data)), data_len, 0, 0) != BZ_OK ||
              dest != size)
            c.fail("bz2 chunk does not decompress to its stated size");
        } else if (method == "lz4") {
          raw.resize(size);
          unsigned dest = size;
          if (roslz4_buffToBuffDecompress(const_cast<char*>(reinterpret_cast<const char*>(data)), data_len,
                                          reinterpret_cast<char*>(raw.data()), &dest) != ROSLZ4_OK ||
              dest != size)
            c.fail("lz4 chunk does not decompress to its stated size");
        } else {
          c.fail("unknown chunk compression '" + method + "'");
        }
        records(Cursor{path, raw.data(), raw.data(), raw.data() + raw.size(), c.base + static_cast<std::size_t>(data - c.begin)},
                false);
      }
      // Bag header (0x03), index data (0x04) and chunk info (0x06) carry nothing we need.
    }
  }
};

}  // namespace

std::vector<BagMessage> readBag(const std::string& path, const std::vector<std::string>& topics) {
  const std::string bytes = readWholeFile(path);
  const std::string magic = "#ROSBAG V2.0\n";
  if (bytes.compare(0, magic.size(), magic) != 0)
    throw InputError(path, 0, "", "not a ROS bag 2.0 (the file does not start with '#ROSBAG V2.0')");
  const auto* b = reinterpret_cast<const std::uint8_t*>(bytes.data());
  Walker w{path, topics, {}, {}, 0};
  w.records(Cursor{path, b, b + magic.size(), b + bytes.size(), 0}, true);
  std::stable_sort(w.out.begin(), w.out.end(), [](const BagMessage& x, const BagMessage& y) { return x.time < y.time; });
  return std::move(w.out);
}

}  // namespace intentguide::rosbridge
