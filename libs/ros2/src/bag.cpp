#include "intentguide/ros2/bag.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "intentguide/core/error.hpp"
#include "intentguide/core/trial_segmenter.hpp"
#include "intentguide/ros2/cdr.hpp"
#include "intentguide/ros2/messages.hpp"

namespace intentguide::ros2 {
namespace fs = std::filesystem;
namespace {

struct DbClose {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
struct StmtClose {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Db = std::unique_ptr<sqlite3, DbClose>;
using Stmt = std::unique_ptr<sqlite3_stmt, StmtClose>;

void refuseMcap(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[8] = {};
  in.read(magic, sizeof magic);
  if (std::string(magic, 5) == "\x89MCAP")
    throw InputError(file, 0, "",
                     "an MCAP bag: not read (Debian 12 has no MCAP reader library); convert it with "
                     "`ros2 bag convert` to sqlite3, or record with `ros2 bag record -s sqlite3`");
}

Db open(const std::string& file) {
  refuseMcap(file);
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(file.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
  Db db(raw);
  if (rc != SQLITE_OK) throw InputError(file, 0, "", fmt::format("cannot open as sqlite3: {}", sqlite3_errstr(rc)));
  return db;
}

Stmt prepare(sqlite3* db, const std::string& file, const char* sql) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &raw, nullptr) != SQLITE_OK)
    throw InputError(file, 0, "", fmt::format("not a rosbag2 sqlite3 bag ({})", sqlite3_errmsg(db)));
  return Stmt(raw);
}

std::string text(sqlite3_stmt* s, int col) {
  const auto* p = sqlite3_column_text(s, col);
  return p ? reinterpret_cast<const char*>(p) : "";
}

struct TopicRow {
  std::int64_t id;
  BagTopic topic;
};

std::vector<TopicRow> topicRows(sqlite3* db, const std::string& file) {
  Stmt s = prepare(db, file,
                   "SELECT t.id, t.name, t.type, t.serialization_format, "
                   "(SELECT COUNT(*) FROM messages m WHERE m.topic_id = t.id) FROM topics t ORDER BY t.id");
  std::vector<TopicRow> out;
  int rc = 0;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW)
    out.push_back(
        {sqlite3_column_int64(s.get(), 0),
         {text(s.get(), 1), text(s.get(), 2), text(s.get(), 3), static_cast<std::uint64_t>(sqlite3_column_int64(s.get(), 4))}});
  if (rc != SQLITE_DONE) throw InputError(file, 0, "", fmt::format("reading the topics: {}", sqlite3_errmsg(db)));
  return out;
}

}  // namespace

std::vector<std::string> bagFiles(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path))
      if (e.path().extension() == ".db3") out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    if (out.empty()) {
      for (const auto& e : fs::directory_iterator(path))
        if (e.path().extension() == ".mcap") refuseMcap(e.path().string());
      throw InputError(path, 0, "", "a folder with no .db3 file: not a rosbag2 sqlite3 bag");
    }
    return out;
  }
  if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "", "no such file or folder");
  return {path};
}

std::vector<BagTopic> readBagTopics(const std::string& path) {
  std::vector<BagTopic> out;
  for (const auto& file : bagFiles(path)) {
    Db db = open(file);
    for (auto& row : topicRows(db.get(), file)) {
      auto it = std::find_if(out.begin(), out.end(), [&](const BagTopic& t) { return t.name == row.topic.name; });
      if (it == out.end())
        out.push_back(row.topic);
      else
        it->count += row.topic.count;
    }
  }
  return out;
}

std::vector<BagMessage> readBagMessages(const std::string& path, const std::vector<std::string>& topics) {
  std::vector<BagMessage> out;
  for (const auto& file : bagFiles(path)) {
    Db db = open(file);
    const auto rows = topicRows(db.get(), file);
    Stmt s = prepare(db.get(), file, "SELECT id, topic_id, timestamp, data FROM messages ORDER BY timestamp, id");
    int rc = 0;
    while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
      const std::int64_t id = sqlite3_column_int64(s.get(), 0), topic_id = sqlite3_column_int64(s.get(), 1);
      const auto it = std::find_if(rows.begin(), rows.end(), [&](const TopicRow& r) { return r.id == topic_id; });
      if (it == rows.end())
        throw InputError(file, static_cast<std::size_t>(id), "", fmt::format("topic id {} is not in the topics table", topic_id),
                         "message");
      if (!topics.empty() && std::find(topics.begin(), topics.end(), it->topic.name) == topics.end()) continue;
      if (it->topic.serialization_format != "cdr")
        throw InputError(file, static_cast<std::size_t>(id), it->topic.name,
                         fmt::format("serialization format '{}' (only cdr is read)", it->topic.serialization_format), "topic");
      BagMessage m;
      m.topic = it->topic.name;
      m.type = it->topic.type;
      m.time_ns = sqlite3_column_int64(s.get(), 2);
      m.id = id;
      m.file = file;
      const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.get(), 3));
      m.data.assign(blob, blob + sqlite3_column_bytes(s.get(), 3));
      out.push_back(std::move(m));
    }
    if (rc != SQLITE_DONE) throw InputError(file, 0, "", fmt::format("reading the messages: {}", sqlite3_errmsg(db.get())));
  }
  std::stable_sort(out.begin(), out.end(), [](const BagMessage& a, const BagMessage& b) { return a.time_ns < b.time_ns; });
  return out;
}

bool sameRosType(const std::string& a, const std::string& b) {
  auto norm = [](std::string s) {
    const auto p = s.find("/msg/");
    if (p != std::string::npos) s.erase(p, 4);
    return s;
  };
  return norm(a) == norm(b);
}

std::vector<Trial> bagToTrials(const std::string& path, const RecordingOptions& options) {
  const auto& tp = options.topics;
  const bool from_tf = !options.ee_frame.empty();
  const auto messages = readBagMessages(path, recordingStreams(options));
  TrialSegmenter seg(options, path,
                     std::any_of(messages.begin(), messages.end(), [&](const BagMessage& m) { return m.topic == tp.clutch; }));
  for (const BagMessage& m : messages) {
    const auto where = [&](const std::string& msg) {
      return InputError(m.file, static_cast<std::size_t>(m.id), m.topic, msg, "topic");
    };
    const auto seconds = [&](const Header& h) {
      return h.stamp.sec == 0 && h.stamp.nanosec == 0 ? 1e-9 * static_cast<double>(m.time_ns) : toSeconds(h.stamp);
    };
    const auto as = [&]<class M>(M& out) {
      if (!sameRosType(m.type, RosType<M>::ros)) throw where(fmt::format("expected {}, found {}", RosType<M>::ros, m.type));
      try {
        decode(m.data, out);
      } catch (const CdrError& e) {
        throw where(fmt::format("cannot decode the {}: {}", RosType<M>::ros, e.what()));
      }
    };
    try {
      if (m.topic == tp.clutch) {
        Bool b;
        as(b);
        seg.clutch(b.data);
      } else if (m.topic == tp.goal) {
        Int32 g;
        as(g);
        seg.goal(g.data);
      } else if (m.topic == tp.objects && options.objects.empty()) {
        PoseArray a;
        as(a);
        feedObjects(seg, a);
      } else if (from_tf && (m.topic == tp.tf || m.topic == tp.tf_static)) {
        TFMessage tf;
        as(tf);
        feedTransforms(seg, tf, seconds, m.topic == tp.tf_static);
      } else if (m.topic == tp.ee && !from_tf) {
        PoseStamped ps;
        as(ps);
        feedEePose(seg, ps, seconds);
      }
    } catch (const std::invalid_argument& e) {
      throw where(e.what());
    }
  }
  return seg.finish();
}

}  // namespace intentguide::ros2
