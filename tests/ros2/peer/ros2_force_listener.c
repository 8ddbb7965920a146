/* A ROS 2 subscriber's view of intentguide, in plain C on Cyclone DDS: it knows only the ROS 2
 * topic name (/intentguide/handle/force -> rt/intentguide/handle/force), the type name
 * (geometry_msgs::msg::dds_::WrenchStamped_) and ROS 2's default QoS, as rmw_cyclonedds_cpp
 * would subscribe. Listens for SECONDS on domain $ROS_DOMAIN_ID and prints what arrived;
 * exits 1 when fewer than MIN_RATE messages per second came, or none with a non-zero force. */
#include <dds/dds.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "wrench_stamped.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char** argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: %s SECONDS MIN_RATE_HZ\n", argv[0]);
    return 2;
  }
  const double seconds = atof(argv[1]), min_rate = atof(argv[2]);
  const char* env = getenv("ROS_DOMAIN_ID");
  const dds_domainid_t domain = env ? (dds_domainid_t)atoi(env) : 0;
  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) return 2;
  const dds_entity_t topic =
      dds_create_topic(participant, &geometry_msgs_msg_dds__WrenchStamped__desc, "rt/intentguide/handle/force", NULL, NULL);
  dds_qos_t* qos = dds_create_qos(); /* rmw_qos_profile_default */
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  const dds_entity_t ws = dds_create_waitset(participant);
  dds_waitset_attach(ws, dds_create_readcondition(reader, DDS_ANY_STATE), 0);

  long count = 0, nonzero = 0, bad_frame = 0;
  double first = -1, last = -1, gap = 0, max_force = 0;
  const double end = now_s() + seconds;
  while (now_s() < end) {
    dds_waitset_wait(ws, NULL, 0, DDS_MSECS(100));
    void* samples[64] = {NULL};
    dds_sample_info_t infos[64];
    const dds_return_t n = dds_take(reader, samples, infos, 64, 64);
    const double t = now_s();
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const geometry_msgs_msg_dds__WrenchStamped_* w = samples[i];
      const double f = sqrt(w->wrench.force.x * w->wrench.force.x + w->wrench.force.y * w->wrench.force.y +
                            w->wrench.force.z * w->wrench.force.z);
      if (f > 1e-6) ++nonzero;
      if (f > max_force) max_force = f;
      if (!w->header.frame_id || w->header.frame_id[0] == '\0') ++bad_frame;
      if (first < 0) first = t;
      if (last > 0 && t - last > gap) gap = t - last;
      last = t;
      ++count;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
  }
  const double span = last > first ? last - first : 0;
  const double rate = span > 0 ? (double)(count - 1) / span : 0;
  printf(
      "{\"messages\": %ld, \"rate_hz\": %.1f, \"largest_gap_ms\": %.2f, \"nonzero\": %ld, \"max_force_n\": %.3f, \"no_frame\": "
      "%ld}\n",
      count, rate, 1e3 * gap, nonzero, max_force, bad_frame);
  dds_delete(participant);
  return (rate >= min_rate && nonzero > 0 && bad_frame == 0) ? 0 : 1;
}
