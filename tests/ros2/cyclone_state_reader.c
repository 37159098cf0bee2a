/* A second DDS vendor reads a --ros2-names mission: Cyclone DDS, with the
 * type code idlc generates from idl/formation.idl, subscribes to the ROS 2
 * name of the UAVs' state stream uav/state (rt/uav/state) under the ROS 2
 * type name (formation_msgs::msg::dds_::UavState_), as a ROS 2 node on
 * rmw_cyclonedds would, and keeps UAV K's samples. It prints one line per
 * sample of UAV K:
 *   sample id=1 mission=<hex> step=12 round=-1 role=lead x=... y=... z=...
 * and exits 0 after COUNT samples, 1 if they did not come within SECONDS.
 *
 *   cyclone_state_reader DOMAIN UAV COUNT SECONDS
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "formation.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: %s DOMAIN UAV COUNT SECONDS\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)strtoul(argv[1], NULL, 10);
  const int uav = atoi(argv[2]), count = atoi(argv[3]);
  const dds_time_t patience = DDS_SECS(atoi(argv[4]));
  char topic_name[64];
  snprintf(topic_name, sizeof topic_name, "rt/uav/state");

  /* The IDL's type under the name a ROS 2 node gives it: the same CDR. */
  dds_topic_descriptor_t descriptor = formation_msg_UavState_desc;
  descriptor.m_typename = "formation_msgs::msg::dds_::UavState_";

  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "cyclone_state_reader: dds_create_participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  const dds_entity_t topic = dds_create_topic(participant, &descriptor, topic_name, NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "cyclone_state_reader: dds_create_topic %s: %s\n", topic_name, dds_strretcode(-topic));
    return 1;
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 64);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (reader < 0) {
    fprintf(stderr, "cyclone_state_reader: dds_create_reader: %s\n", dds_strretcode(-reader));
    return 1;
  }
  printf("cyclone_state_reader: reading %s as %s on domain %u\n", topic_name, descriptor.m_typename, (unsigned)domain);
  fflush(stdout);

  const dds_entity_t waitset = dds_create_waitset(participant);
  const dds_entity_t readable = dds_create_readcondition(reader, DDS_ANY_STATE);
  dds_waitset_attach(waitset, readable, reader);
  const dds_time_t end = dds_time() + patience;
  int got = 0;
  formation_msg_UavState* sample = formation_msg_UavState__alloc();
  void* samples[1] = {sample};
  dds_sample_info_t info[1];
  while (got < count && dds_time() < end) {
    dds_waitset_wait_until(waitset, NULL, 0, end);
    int n;
    while (got < count && (n = dds_take(reader, samples, info, 1, 1)) > 0) {
      if (!info[0].valid_data) continue;
      const formation_msg_UavState* s = sample;
      if (s->id != uav) continue; /* the stream carries every UAV's states */
      printf("sample id=%" PRId32 " mission=%016" PRIx64 " step=%" PRId32 " round=%" PRId32
             " role=%s links=%" PRIu32 " x=%.17g y=%.17g z=%.17g\n",
             s->id, s->mission, s->step, s->round, s->role, s->links._length, s->position.x, s->position.y,
             s->position.z);
      ++got;
    }
    fflush(stdout);
  }
  formation_msg_UavState_free(sample, DDS_FREE_ALL);
  dds_delete(participant);
  if (got < count) {
    fprintf(stderr, "cyclone_state_reader: %d of %d samples in %s s\n", got, count, argv[4]);
    return 1;
  }
  return 0;
}
