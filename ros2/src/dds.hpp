#pragma once
// A thin C++ layer over Cyclone DDS's C API for the ROS 2 node: participant, ROS 2 QoS
// profiles, typed writers/readers over idlc-generated types, and the clear log lines a user
// needs when a peer does not match (QoS mismatch, wrong type, no peer). Only ros2/ includes it.
#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace intentguide::dds {

/// One line to the console, as ROS 2 prints them ("[INFO] [seconds] [intentguide]: text").
void log(const char* level, const std::string& text);

/// ROS 2's QoS profiles (rmw_qos_profile_default, rmw_qos_profile_sensor_data).
struct Qos {
  bool reliable{true};
  int depth{10};
  bool transient_local{false};
  [[nodiscard]] static Qos ros2Default() { return {}; }
  [[nodiscard]] static Qos sensorData() { return {false, 5, false}; }
  [[nodiscard]] static Qos latched() { return {true, 1, true}; }  ///< a ROS 1 latched topic's equivalent
  [[nodiscard]] std::string describe() const;
};

/// The ROS 2 DDS topic name of a ROS name: "/intentguide/handle/force" -> "rt/intentguide/handle/force".
[[nodiscard]] std::string ddsTopicName(const std::string& ros_name);

/// The domain from ROS_DOMAIN_ID (0 when unset); throws std::invalid_argument when it is not 0..232.
[[nodiscard]] dds_domainid_t rosDomainId();

class Participant {
 public:
  explicit Participant(dds_domainid_t domain);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  [[nodiscard]] dds_entity_t id() const noexcept { return id_; }
  [[nodiscard]] dds_domainid_t domain() const noexcept { return domain_; }

  /// Registers an endpoint for the discovery check (check()).
  /// `expect_peer`: a reader without a publisher after a while is worth a warning.
  void watch(const std::string& topic, const std::string& type, bool is_reader, dds_entity_t entity, bool expect_peer);
  /// Run every ~100 ms off the loop: logs remote endpoints on our topics with another type,
  /// readers that still have no publisher `no_peer_after` s after start, and peers leaving.
  void check(double since_start, double no_peer_after = 3.0);

 private:
  struct Watched {
    std::string topic, type;
    bool is_reader;
    dds_entity_t entity;
    bool expect_peer;
    bool warned_alone{false};
    std::uint32_t matched{0};
  };
  dds_entity_t id_{0};
  dds_domainid_t domain_;
  dds_entity_t builtin_pub_{0}, builtin_sub_{0};
  std::vector<Watched> watched_;
  std::vector<std::string> reported_;  // "topic|type" of wrong-type endpoints already logged
};

/// Creates the topic and the endpoint's QoS; listeners log QoS mismatches once each.
dds_entity_t makeTopic(const Participant& p, const dds_topic_descriptor_t& desc, const std::string& ros_name);
dds_qos_t* makeQos(const Qos& q);
dds_listener_t* makeListener(const std::string& ros_name, const Qos& qos);
/// A reader or writer of `ros_name` with `qos` and the mismatch listeners, registered for the
/// discovery check (`expect_peer`: a reader without a publisher is worth a warning).
dds_entity_t makeEndpoint(Participant& p, const dds_topic_descriptor_t& desc, const std::string& ros_name, const Qos& qos,
                          bool is_reader, bool expect_peer);

template <class T>
class Writer {
 public:
  Writer(Participant& p, const dds_topic_descriptor_t& desc, const std::string& ros_name, const Qos& qos)
      : name_(ros_name), id_(makeEndpoint(p, desc, ros_name, qos, false, false)) {}
  /// False (counted) when DDS refuses the sample; never blocks for a best-effort reader.
  bool write(const T& sample) noexcept {
    const dds_return_t rc = dds_write(id_, &sample);
    if (rc < 0) ++failures_;
    return rc >= 0;
  }
  [[nodiscard]] long failures() const noexcept { return failures_; }
  [[nodiscard]] dds_entity_t id() const noexcept { return id_; }

 private:
  std::string name_;
  dds_entity_t id_{0};
  long failures_{0};
};

template <class T>
class Reader {
 public:
  /// `optional`: no warning when nobody publishes it (an input the setup may not have).
  Reader(Participant& p, const dds_topic_descriptor_t& desc, const std::string& ros_name, const Qos& qos, bool optional = false)
      : name_(ros_name), id_(makeEndpoint(p, desc, ros_name, qos, true, !optional)) {}
  /// Calls `f(sample)` for each new sample (oldest first); returns how many. Loaned buffers:
  /// no allocation by the caller.
  template <class F>
  int takeAll(F&& f) {
    int total = 0;
    for (;;) {
      void* samples[16] = {};
      dds_sample_info_t infos[16];
      const dds_return_t n = dds_take(id_, samples, infos, 16, 16);
      if (n <= 0) break;
      for (int i = 0; i < n; ++i)
        if (infos[i].valid_data) f(*static_cast<const T*>(samples[i])), ++total;
      dds_return_loan(id_, samples, n);
      if (n < 16) break;
    }
    return total;
  }
  [[nodiscard]] dds_entity_t id() const noexcept { return id_; }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }

 private:
  std::string name_;
  dds_entity_t id_{0};
};

}  // namespace intentguide::dds
