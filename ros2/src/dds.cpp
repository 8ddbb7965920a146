#include "dds.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <deque>

namespace intentguide::dds {
namespace {

std::mutex log_mutex;

const char* policyName(dds_qos_policy_id_t id) {
  switch (id) {
    case DDS_RELIABILITY_QOS_POLICY_ID: return "reliability";
    case DDS_DURABILITY_QOS_POLICY_ID: return "durability";
    case DDS_HISTORY_QOS_POLICY_ID: return "history";
    case DDS_DEADLINE_QOS_POLICY_ID: return "deadline";
    case DDS_LIVELINESS_QOS_POLICY_ID: return "liveliness";
    case DDS_OWNERSHIP_QOS_POLICY_ID: return "ownership";
    case DDS_PRESENTATION_QOS_POLICY_ID: return "presentation";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID: return "destination order";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID: return "data representation";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID: return "type consistency";
    default: return "a QoS policy";
  }
}

struct ListenerArg {
  std::string topic, qos;
};
// Listener arguments live as long as the process (entities are deleted with the participant).
std::deque<ListenerArg>& listenerArgs() {
  static std::deque<ListenerArg> args;
  return args;
}

void onRequestedIncompatible(dds_entity_t, const dds_requested_incompatible_qos_status_t s, void* arg) {
  const auto* a = static_cast<const ListenerArg*>(arg);
  log("WARN", fmt::format("QoS mismatch: a publisher of {} is not matched: its {} is incompatible with this reader's ({}); "
                          "{} publisher(s) refused so far",
                          a->topic, policyName(static_cast<dds_qos_policy_id_t>(s.last_policy_id)), a->qos, s.total_count));
}
void onOfferedIncompatible(dds_entity_t, const dds_offered_incompatible_qos_status_t s, void* arg) {
  const auto* a = static_cast<const ListenerArg*>(arg);
  log("WARN", fmt::format("QoS mismatch: a subscriber of {} is not matched: it requests a {} this writer ({}) does not offer; "
                          "{} subscriber(s) refused so far",
                          a->topic, policyName(static_cast<dds_qos_policy_id_t>(s.last_policy_id)), a->qos, s.total_count));
}

}  // namespace

void log(const char* level, const std::string& text) {
  const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const std::lock_guard<std::mutex> lock(log_mutex);
  fmt::print(stderr, "[{}] [{:.6f}] [intentguide]: {}\n", level, now, text);
  std::fflush(stderr);
}

std::string Qos::describe() const {
  return fmt::format("{}, {}, keep-last {}", reliable ? "reliable" : "best effort",
                     transient_local ? "transient local" : "volatile", depth);
}

std::string ddsTopicName(const std::string& ros_name) {
  return "rt" + (ros_name.empty() || ros_name[0] != '/' ? "/" + ros_name : ros_name);
}

dds_domainid_t rosDomainId() {
  const char* env = std::getenv("ROS_DOMAIN_ID");  // NOLINT(concurrency-mt-unsafe): read once at start-up
  if (!env || !*env) return 0;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 0 || v > 232)
    throw std::invalid_argument(fmt::format("ROS_DOMAIN_ID='{}' is not a domain id (0..232)", env));
  return static_cast<dds_domainid_t>(v);
}

Participant::Participant(dds_domainid_t domain) : domain_(domain) {
  id_ = dds_create_participant(domain, nullptr, nullptr);
  if (id_ < 0) throw std::runtime_error(fmt::format("cannot join DDS domain {}: {}", domain, dds_strretcode(id_)));
  builtin_pub_ = dds_create_reader(id_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  builtin_sub_ = dds_create_reader(id_, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
}

Participant::~Participant() { dds_delete(id_); }

void Participant::watch(const std::string& topic, const std::string& type, bool is_reader, dds_entity_t entity,
                        bool expect_peer) {
  watched_.push_back({topic, type, is_reader, entity, expect_peer});
}

void Participant::check(double since_start, double no_peer_after) {
  // Remote endpoints on one of our topics with another type: DDS never matches them.
  for (const dds_entity_t builtin : {builtin_pub_, builtin_sub_}) {
    if (builtin <= 0) continue;
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_take(builtin, samples, infos, 16, 16);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      if (!e->topic_name || !e->type_name) continue;
      for (const auto& w : watched_) {
        if (w.topic != e->topic_name || w.type == e->type_name) continue;
        const std::string key = w.topic + "|" + e->type_name;
        if (std::find(reported_.begin(), reported_.end(), key) != reported_.end()) continue;
        reported_.push_back(key);
        log("ERROR", fmt::format("wrong type: {} is {} by a peer as '{}'; this node {} '{}' (not matched: check the message "
                                 "package and the RMW's type names)",
                                 w.topic, builtin == builtin_pub_ ? "published" : "subscribed", e->type_name,
                                 w.is_reader ? "subscribes" : "publishes", w.type));
      }
    }
    if (n > 0) dds_return_loan(builtin, samples, n);
  }
  for (auto& w : watched_) {
    std::uint32_t count = 0;
    if (w.is_reader) {
      dds_subscription_matched_status_t s{};
      if (dds_get_subscription_matched_status(w.entity, &s) == DDS_RETCODE_OK) count = s.current_count;
    } else {
      dds_publication_matched_status_t s{};
      if (dds_get_publication_matched_status(w.entity, &s) == DDS_RETCODE_OK) count = s.current_count;
    }
    if (w.is_reader && count == 0 && w.matched > 0)
      log("WARN", fmt::format("the last publisher of {} left", w.topic));
    else if (w.is_reader && count > w.matched)
      log("INFO", fmt::format("{}: {} publisher(s) matched", w.topic, count));
    if (w.is_reader && w.expect_peer && count == 0 && since_start > no_peer_after && !w.warned_alone && w.matched == 0) {
      w.warned_alone = true;
      log("WARN", fmt::format("no publisher of {} after {:.0f} s (same ROS_DOMAIN_ID={}? RMW on DDS with the rt/ prefix?)",
                              w.topic, no_peer_after, domain_));
    }
    w.matched = count;
  }
}

dds_entity_t makeTopic(const Participant& p, const dds_topic_descriptor_t& desc, const std::string& ros_name) {
  const std::string name = ddsTopicName(ros_name);
  const dds_entity_t t = dds_create_topic(p.id(), &desc, name.c_str(), nullptr, nullptr);
  if (t < 0)
    throw std::runtime_error(fmt::format("cannot create the DDS topic {} ({}): {}", name, desc.m_typename, dds_strretcode(t)));
  return t;
}

dds_qos_t* makeQos(const Qos& q) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_MSECS(100));
  dds_qset_durability(qos, q.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, q.depth);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;  // what ROS 2's RMWs write
  dds_qset_data_representation(qos, 1, &xcdr1);
  return qos;
}

dds_entity_t makeEndpoint(Participant& p, const dds_topic_descriptor_t& desc, const std::string& ros_name, const Qos& qos,
                          bool is_reader, bool expect_peer) {
  const dds_entity_t topic = makeTopic(p, desc, ros_name);
  dds_qos_t* q = makeQos(qos);
  dds_listener_t* l = makeListener(ros_name, qos);
  const dds_entity_t id = is_reader ? dds_create_reader(p.id(), topic, q, l) : dds_create_writer(p.id(), topic, q, l);
  dds_delete_qos(q);
  dds_delete_listener(l);
  if (id < 0)
    throw std::runtime_error(
        fmt::format("cannot create the {} of {}: {}", is_reader ? "reader" : "writer", ros_name, dds_strretcode(id)));
  p.watch(ddsTopicName(ros_name), desc.m_typename, is_reader, id, expect_peer);
  return id;
}

dds_listener_t* makeListener(const std::string& ros_name, const Qos& qos) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  listenerArgs().push_back({ddsTopicName(ros_name), qos.describe()});
  dds_listener_t* l = dds_create_listener(&listenerArgs().back());
  dds_lset_requested_incompatible_qos(l, onRequestedIncompatible);
  dds_lset_offered_incompatible_qos(l, onOfferedIncompatible);
  return l;
}

}  // namespace intentguide::dds
