/* A Cyclone DDS program (another vendor's DDS) that talks to flexmdo:
 *   cyclone_peer snapshot TIMEOUT_S   late-joins flexmdo/diagnostics/matrix_snapshot
 *                                     (written by Fast DDS) and prints its FNV-1a checksum;
 *   cyclone_peer echo TIMEOUT_S       sends an EchoRequest to a flexmdo-echo service
 *                                     and prints the reply.
 * Built from the same idl/*.idl with Cyclone's idlc. Exit 0 on success. */
#include "dds/dds.h"
#include "echo.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint64_t fnv1a(const void* data, size_t size, uint64_t hash) {
  const unsigned char* b = (const unsigned char*)data;
  for (size_t i = 0; i < size; ++i) {
    hash ^= b[i];
    hash *= 1099511628211ULL;
  }
  return hash;
}

static int snapshot(dds_entity_t participant, double timeout_s) {
  dds_entity_t topic = dds_create_topic(participant, &flexmdo_MatrixSnapshot_desc,
                                        "flexmdo/diagnostics/matrix_snapshot", NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  void* samples[1] = {NULL};
  dds_sample_info_t info[1];
  dds_time_t end = dds_time() + (dds_duration_t)(timeout_s * 1e9);
  while (dds_time() < end) {
    int n = dds_take(reader, samples, info, 1, 1);
    if (n > 0 && info[0].valid_data) {
      const flexmdo_MatrixSnapshot* s = samples[0];
      uint64_t h = fnv1a(s->matrices.stiffness_si._buffer,
                         s->matrices.stiffness_si._length * sizeof(double), 14695981039346656037ULL);
      h = fnv1a(s->matrices.mass_si._buffer, s->matrices.mass_si._length * sizeof(double), h);
      printf("cyclone received %s dofs %u checksum %" PRIu64 " (writer said %" PRIu64 ")\n",
             s->snapshot_id, s->matrices.dof_count, h, s->checksum);
      int ok = h == s->checksum;
      dds_return_loan(reader, samples, n);
      return ok ? 0 : 1;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    dds_sleepfor(DDS_MSECS(20));
  }
  printf("cyclone: no snapshot within %.1f s\n", timeout_s);
  return 2;
}

static int echo(dds_entity_t participant, double timeout_s) {
  dds_entity_t req_topic = dds_create_topic(participant, &flexmdo_EchoRequest_desc,
                                            "flexmdo/echo/request", NULL, NULL);
  dds_entity_t rep_topic = dds_create_topic(participant, &flexmdo_EchoReply_desc,
                                            "flexmdo/echo/reply", NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_entity_t writer = dds_create_writer(participant, req_topic, qos, NULL);
  dds_entity_t reader = dds_create_reader(participant, rep_topic, qos, NULL);
  dds_delete_qos(qos);

  double payload[3] = {1.5, -2.0, 4.25};
  flexmdo_EchoRequest req;
  memset(&req, 0, sizeof(req));
  req.header.study_id = "";
  req.header.sender_service = "cyclone-client";
  req.header.sender_implementation = "cyclone_peer";
  req.header.sender_instance = "cyclone/peer/1";
  req.header.target_instance = ""; /* any worker: there is one in this test */
  req.header.request_id = 4242;
  req.payload._length = req.payload._maximum = 3;
  req.payload._buffer = payload;
  req.matrices.component_name = "";
  req.matrices.implementation = "";
  req.repeat_count = 1;

  dds_time_t end = dds_time() + (dds_duration_t)(timeout_s * 1e9);
  dds_time_t next_send = 0;
  void* samples[1] = {NULL};
  dds_sample_info_t info[1];
  while (dds_time() < end) {
    if (dds_time() >= next_send) { /* resend until accepted: matching may be late */
      dds_write(writer, &req);
      next_send = dds_time() + DDS_MSECS(500);
    }
    int n = dds_take(reader, samples, info, 1, 1);
    if (n > 0 && info[0].valid_data) {
      const flexmdo_EchoReply* r = samples[0];
      int mine = strcmp(r->header.target_instance, "cyclone/peer/1") == 0 && r->header.request_id == 4242;
      if (mine && r->status.code == flexmdo_REPLY_ACCEPTED) next_send = end;
      if (mine && r->status.code != flexmdo_REPLY_ACCEPTED) {
        int ok = r->status.code == flexmdo_REPLY_OK && r->payload._length == 6 &&
                 r->payload._buffer[5] == 4.25;
        printf("cyclone got reply from %s (%s): code %d, %u values: %s\n", r->header.sender_instance,
               r->header.sender_implementation, (int)r->status.code, r->payload._length,
               ok ? "ok" : "WRONG");
        dds_return_loan(reader, samples, n);
        return ok ? 0 : 1;
      }
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    dds_sleepfor(DDS_MSECS(10));
  }
  printf("cyclone: no echo reply within %.1f s\n", timeout_s);
  return 2;
}

int main(int argc, char** argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: cyclone_peer snapshot|echo TIMEOUT_S\n");
    return 2;
  }
  const char* domain_text = getenv("FLEXMDO_DOMAIN_ID");
  dds_domainid_t domain = domain_text ? (dds_domainid_t)atoi(domain_text) : 0;
  dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "cyclone_peer: dds_create_participant: %s\n", dds_strretcode(-participant));
    return 2;
  }
  double timeout_s = atof(argv[2]);
  int rc = strcmp(argv[1], "snapshot") == 0 ? snapshot(participant, timeout_s)
                                             : echo(participant, timeout_s);
  dds_delete(participant);
  return rc;
}
