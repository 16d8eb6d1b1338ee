// flexmdo-monitor: watches a running flexmdo system without disturbing it.
// It only creates readers (no writer, no request), so a study never sees it.
//
//   flexmdo-monitor services [--wait-s S]            live services: kind, implementation, host, state
//   flexmdo-monitor loads [--study ID] [--count N] [--timeout-s S]
//                                                   each load set: study, iteration, peak root loads
//   flexmdo-monitor progress [--study ID] [--count N] [--timeout-s S]
//   flexmdo-monitor echo TOPIC [--count N] [--timeout-s S]   any flexmdo state topic as JSON lines
//                                                   (flexmdo-dashboard replay shows such a file)
//
// State topics are durable (TRANSIENT_LOCAL), so a monitor started mid-study
// prints the current load sets and progress at once. --timeout-s 0: until
// SIGINT/SIGTERM. Several monitors on other workstations work the same way
// through the discovery server (FLEXMDO_DISCOVERY_SERVER, docs/deployment.md).
#include "loads_node.hpp"
#include "watch.hpp"

#include "flexmdo/dds/cli.hpp"
#include "flexmdo/dds/entities.hpp"
#include "flexmdo/dds/shutdown.hpp"
#include "flexmdo/dds/status.hpp"
#include "flexmdo/dds/topics.hpp"
#include "flexmdo/util/errors.hpp"

#include "statusPubSubTypes.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

namespace flexmdo::monitor {

namespace {

using loads::to_json;  // the load set's JSON, beside the samples' (watch.hpp)
using watch::state_name;
using watch::to_json;

/// Runs `take` until count samples (0: no limit) or timeout (0: until a signal).
template <class F>
int follow(int count, double timeout_s, F take) {
  dds::install_shutdown_handlers();
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int seen = 0;
  while (!dds::shutdown_requested() && (count == 0 || seen < count)) {
    const double left = timeout_s > 0 ? std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count() : 0.5;
    if (timeout_s > 0 && left <= 0) break;
    if (take(std::min(0.5, left))) ++seen;
  }
  std::fflush(stdout);
  return count > 0 && seen < count ? 4 : 0;  // 4: fewer samples than asked for within the timeout
}

void print_load_set(const flexmdo::LoadSet& set) { std::printf("%s", watch::load_set_text(loads::to_json(set)).c_str()); }

}  // namespace

int run_services(const dds::ParticipantOptions& popts, double wait_s) {
  dds::Participant participant(popts);
  dds::StatusTracker tracker(participant);
  std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
  const auto all = tracker.all();
  int live = 0;
  std::printf("%-14s %-26s %-14s %-7s %-9s %6s %8s %7s  %s\n", "kind", "implementation", "host", "pid", "state", "queue",
              "served", "failed", "instance");
  for (const auto& [s, is_live] : all) {
    if (!is_live) continue;
    ++live;
    std::printf("%-14s %-26s %-14s %-7d %-9s %6u %8llu %7llu  %s\n", s.service_kind().c_str(), s.implementation().c_str(),
                s.host().c_str(), s.pid(), state_name(s.state()), s.queue_length(),
                static_cast<unsigned long long>(s.requests_served()), static_cast<unsigned long long>(s.requests_failed()),
                s.instance_id().c_str());
  }
  std::printf("%d live service%s (heard for %.1f s)\n", live, live == 1 ? "" : "s", wait_s);
  return 0;
}

int run_loads(const dds::ParticipantOptions& popts, const std::string& study, int count, double timeout_s, bool json) {
  dds::Participant participant(popts);
  dds::Reader<LoadSetPubSubType> reader(participant, dds::kLoadSetTopic, dds::profile::kStateReader);
  return follow(count, timeout_s, [&](double t) {
    auto s = reader.take_data(t);
    if (!s || (!study.empty() && s->study_id() != study)) return false;
    if (json) {
      std::printf("%s\n", loads::to_json(*s).dump().c_str());
    } else {
      print_load_set(*s);
    }
    std::fflush(stdout);
    return true;
  });
}

int run_progress(const dds::ParticipantOptions& popts, const std::string& study, int count, double timeout_s) {
  dds::Participant participant(popts);
  dds::Reader<StudyProgressPubSubType> reader(participant, dds::kStudyProgressTopic, dds::profile::kStateReader);
  return follow(count, timeout_s, [&](double t) {
    auto p = reader.take_data(t);
    if (!p || (!study.empty() && p->study_id() != study)) return false;
    std::printf("%s\n", watch::progress_text(watch::to_json(*p)).c_str());
    std::fflush(stdout);
    return true;
  });
}

namespace {
/// Every sample of a topic as one JSON line.
template <class PubSubType>
int echo_json(const dds::ParticipantOptions& popts, const char* topic, const char* profile, int count, double timeout_s) {
  dds::Participant participant(popts);
  dds::Reader<PubSubType> reader(participant, topic, profile);
  return follow(count, timeout_s, [&](double t) {
    auto sample = reader.take_data(t);
    if (sample) std::printf("%s\n", to_json(*sample).dump().c_str());
    return sample.has_value();
  });
}
}  // namespace

int run_echo(const dds::ParticipantOptions& popts, const std::string& topic, int count, double timeout_s) {
  if (topic == dds::kLoadSetTopic) {
    return echo_json<LoadSetPubSubType>(popts, dds::kLoadSetTopic, dds::profile::kStateReader, count, timeout_s);
  }
  if (topic == dds::kStatusTopic) {
    return echo_json<ServiceStatusPubSubType>(popts, dds::kStatusTopic, dds::profile::kStatusReader, count, timeout_s);
  }
  if (topic == dds::kStudyProgressTopic) {
    return echo_json<StudyProgressPubSubType>(popts, dds::kStudyProgressTopic, dds::profile::kStateReader, count,
                                              timeout_s);
  }
  if (topic == dds::kStudySummaryTopic) {
    return echo_json<StudySummaryPubSubType>(popts, dds::kStudySummaryTopic, dds::profile::kStateReader, count,
                                             timeout_s);
  }
  throw InvalidInput("echo: topic '" + topic + "' is not one it can print; allowed: " +
                     std::string(dds::kStatusTopic) + ", " + dds::kStudyProgressTopic + ", " + dds::kStudySummaryTopic +
                     ", " + dds::kLoadSetTopic +
                     " (request/reply topics carry one study's traffic: see docs/topics.md)");
}

}  // namespace flexmdo::monitor

int main(int argc, char** argv) {
  CLI::App app{"flexmdo-monitor: watch a running flexmdo system (subscribes only)"};
  app.require_subcommand(1);
  flexmdo::dds::ParticipantOptions popts;
  flexmdo::dds::add_participant_options(app, popts);
  double wait_s = 3, timeout_s = 0;
  int count = 0;
  std::string study, topic;
  bool json = false;
  auto* services = app.add_subcommand("services", "list the live services");
  services->add_option("--wait-s", wait_s, "seconds to listen before listing")->check(CLI::Range(0.1, 600.0));
  auto add_follow = [&](CLI::App* s) {
    s->add_option("--count", count, "stop after this many samples (0: no limit)")->check(CLI::Range(0, 1000000));
    s->add_option("--timeout-s", timeout_s, "stop after this many seconds (0: until SIGINT)")->check(CLI::Range(0.0, 1e6));
  };
  auto* loads = app.add_subcommand("loads", "print each load set as it is published");
  loads->add_option("--study", study, "only this study");
  loads->add_flag("--json", json, "one JSON line per load set");
  add_follow(loads);
  auto* progress = app.add_subcommand("progress", "follow studies' progress");
  progress->add_option("--study", study, "only this study");
  add_follow(progress);
  auto* echo = app.add_subcommand("echo", "print a topic's samples as JSON lines");
  echo->add_option("topic", topic, "flexmdo/status, flexmdo/study/progress, flexmdo/study/summary or flexmdo/loads/load_set")->required();
  add_follow(echo);
  CLI11_PARSE(app, argc, argv);
  popts.super_client = true;  // with a discovery server: hear of every topic, as a monitor must
  return flexmdo::dds::run_reporting_errors("flexmdo-monitor", [&] {
    if (*services) return flexmdo::monitor::run_services(popts, wait_s);
    if (*loads) return flexmdo::monitor::run_loads(popts, study, count, timeout_s, json);
    if (*progress) return flexmdo::monitor::run_progress(popts, study, count, timeout_s);
    if (*echo) return flexmdo::monitor::run_echo(popts, topic, count, timeout_s);
    return 0;
  });
}
