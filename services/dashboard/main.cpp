// flexmdo-dashboard: a running study in the browser. It joins the DDS domain
// subscribe-only (like flexmdo-monitor: no writer, so no study sees it) and
// serves one page on 127.0.0.1 that shows, live, the services, the studies'
// progress, the latest load set, the convergence and the section layout.
//
//   flexmdo-dashboard serve [--listen 127.0.0.1:8787]     live, over DDS
//   flexmdo-dashboard replay SAMPLES.jsonl [--listen ...]  offline (no DDS): a
//        recording of `flexmdo-monitor echo TOPIC` lines, shown the same way
//
// Another address than loopback only when --listen names it, and then only
// with a DDS Security participant profile (deploy/security): the page
// shows what the domain carries. docs/dashboard.md.
#include "view.hpp"
#include "watch.hpp"

#include "loads_node.hpp"

#include "flexmdo/dds/cli.hpp"
#include "flexmdo/dds/entities.hpp"
#include "flexmdo/dds/shutdown.hpp"
#include "flexmdo/dds/status.hpp"
#include "flexmdo/dds/topics.hpp"
#include "flexmdo/util/errors.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <thread>

namespace flexmdo::dashboard {

extern const char* const kIndexHtml;  // web/index.html, embedded at build time

namespace {

struct Listen {
  std::string host;
  int port = 0;
};

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

Listen parse_listen(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw InvalidInput("--listen '" + text + "': expected ADDRESS:PORT, e.g. 127.0.0.1:8787 (port 0: any free port)");
  }
  Listen l;
  l.host = text.substr(0, colon);
  if (l.host.size() > 2 && l.host.front() == '[' && l.host.back() == ']') l.host = l.host.substr(1, l.host.size() - 2);
  try {
    std::size_t used = 0;
    l.port = std::stoi(text.substr(colon + 1), &used);
    if (used != text.size() - colon - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw InvalidInput("--listen '" + text + "': port '" + text.substr(colon + 1) + "' is not a number in [0, 65535]");
  }
  if (l.port < 0 || l.port > 65535) {
    throw InvalidInput("--listen '" + text + "': port " + std::to_string(l.port) + " is outside [0, 65535]");
  }
  return l;
}

std::atomic<bool> stopping{false};

/// Serves the page, /state and /events until SIGINT/SIGTERM.
int serve_http(View& view, const Listen& listen, const std::string& source) {
  httplib::Server server;
  // Every browser's event stream holds a thread: room for several at once.
  server.new_task_queue = [] { return new httplib::ThreadPool(32); };
  server.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(kIndexHtml, "text/html; charset=utf-8");
  });
  server.Get("/state", [&view](const httplib::Request&, httplib::Response& res) {
    nlohmann::json j = {{"sequence", view.sequence()}, {"parts", nlohmann::json::object()}};
    for (const auto& e : view.snapshot()) j["parts"][e.part][e.key] = e.data;
    res.set_content(j.dump(), "application/json");
  });
  server.Get("/stats", [&view](const httplib::Request&, httplib::Response& res) {
    res.set_content(nlohmann::json{{"sequence", view.sequence()}, {"samples", view.counts()}}.dump(), "application/json");
  });
  server.Get("/events", [&view](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-cache");
    auto last = std::make_shared<std::uint64_t>(0);
    auto started = std::make_shared<bool>(false);
    res.set_chunked_content_provider("text/event-stream", [&view, last, started](std::size_t, httplib::DataSink& sink) {
      if (stopping) return false;
      auto send_snapshot = [&] {
        *last = view.sequence();
        std::string text;
        for (const auto& e : view.snapshot()) text += sse_text(e);
        text += "event: synced\ndata: {}\n\n";
        return sink.write(text.data(), text.size());
      };
      if (!*started) {
        *started = true;
        const std::string hello = "retry: 1000\n\n";
        return sink.write(hello.data(), hello.size()) && send_snapshot();
      }
      bool stale = false;
      const auto events = view.wait_after(*last, 1.0, stale);
      if (stale) return send_snapshot();
      std::string text;
      for (const auto& e : events) {
        text += sse_text(e);
        *last = e.sequence;
      }
      if (text.empty()) text = ": idle\n\n";  // finds browsers that went away
      return sink.write(text.data(), text.size());
    });
  });
  int port = listen.port;
  if (port == 0) {
    port = server.bind_to_any_port(listen.host);
  } else if (!server.bind_to_port(listen.host, port)) {
    port = -1;
  }
  if (port < 0) {
    throw InvalidInput("--listen " + listen.host + ":" + std::to_string(listen.port) +
                       ": cannot listen there (port in use, or not an address of this host)");
  }
  std::printf("flexmdo-dashboard: %s; serving on http://%s:%d/\n", source.c_str(),
              listen.host.find(':') != std::string::npos ? ("[" + listen.host + "]").c_str() : listen.host.c_str(), port);
  std::fflush(stdout);
  std::thread watcher([&server] {
    while (!dds::shutdown_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stopping = true;
    server.stop();
  });
  server.listen_after_bind();
  dds::request_shutdown();
  watcher.join();
  return 0;
}

bool has_dds_security(const dds::Participant& p) {
  const auto& props = p.get()->get_qos().properties().properties();
  for (const auto& prop : props) {
    if (prop.name() == "dds.sec.auth.plugin" && !prop.value().empty()) return true;
  }
  return false;
}

}  // namespace

int run_serve(const dds::ParticipantOptions& popts, const std::string& listen_text) {
  const Listen listen = parse_listen(listen_text);
  dds::install_shutdown_handlers();
  dds::Participant participant(popts);
  if (!is_loopback(listen.host) && !has_dds_security(participant)) {
    throw InvalidInput("--listen " + listen_text + ": an address other than loopback (127.0.0.1, ::1) shows the "
                       "domain's data to that network; allowed only with a DDS Security participant profile "
                       "(deploy/security init, FLEXMDO_DDS_PROFILE=flexmdo_secure_dashboard)");
  }
  dds::StatusTracker tracker(participant);
  dds::Reader<StudyProgressPubSubType> progress(participant, dds::kStudyProgressTopic, dds::profile::kStateReader);
  dds::Reader<StudySummaryPubSubType> summary(participant, dds::kStudySummaryTopic, dds::profile::kStateReader);
  dds::Reader<LoadSetPubSubType> load_sets(participant, dds::kLoadSetTopic, dds::profile::kStateReader);
  View view;
  std::thread reader([&] {
    auto last_services = std::chrono::steady_clock::now() - std::chrono::seconds(1);
    while (!dds::shutdown_requested()) {
      // Blocks on the most frequent topic (up to 0.1 s: the other topics' latency), then takes what else came.
      if (auto p = progress.take_data(0.1)) view.apply_progress(watch::to_json(*p));
      while (auto p = progress.take_data(0.0)) view.apply_progress(watch::to_json(*p));
      while (auto s = summary.take_data(0.0)) view.apply_summary(watch::to_json(*s));
      while (auto l = load_sets.take_data(0.0)) view.apply_load_set(loads::to_json(*l));
      const auto now = std::chrono::steady_clock::now();
      if (now - last_services > std::chrono::milliseconds(500)) {
        last_services = now;
        nlohmann::json list = nlohmann::json::array();
        for (const auto& [s, live] : tracker.all()) {
          nlohmann::json j = watch::to_json(s);
          j.erase("time_stamp_unix_ns");  // changes every period; the page shows state, not heartbeats
          j["live"] = live;
          list.push_back(std::move(j));
        }
        view.set_services(std::move(list));
      }
    }
  });
  int rc = 0;
  try {
    rc = serve_http(view, listen, "DDS domain " + std::to_string(dds::resolve(popts).domain_id) + ", subscribe-only");
  } catch (...) {
    dds::request_shutdown();
    reader.join();
    throw;
  }
  reader.join();
  return rc;
}

int run_replay(const std::string& path, const std::string& listen_text, double interval_s) {
  const Listen listen = parse_listen(listen_text);
  if (!is_loopback(listen.host)) {
    throw InvalidInput("--listen " + listen_text + ": replay serves on loopback only (127.0.0.1, ::1)");
  }
  std::ifstream in(path);
  if (!in) throw InvalidInput(path + ": cannot read the recording (lines of `flexmdo-monitor echo TOPIC`)");
  std::vector<nlohmann::json> samples;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      samples.push_back(nlohmann::json::parse(line));
    } catch (const nlohmann::json::exception& e) {
      throw InvalidInput(path + ":" + std::to_string(number) + ": not a JSON sample (" + e.what() + ")");
    }
    if (part_of(samples.back()).empty()) {
      throw InvalidInput(path + ":" + std::to_string(number) +
                         ": a JSON object that is no status, progress, summary or load set sample");
    }
  }
  dds::install_shutdown_handlers();
  View view;
  std::thread feeder([&] {
    for (const auto& s : samples) {
      if (dds::shutdown_requested()) return;
      view.apply_any(s);
      if (interval_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(interval_s));
    }
  });
  const int rc = serve_http(view, listen, path + ", " + std::to_string(samples.size()) + " samples (offline)");
  feeder.join();
  return rc;
}

}  // namespace flexmdo::dashboard

int main(int argc, char** argv) {
  CLI::App app{"flexmdo-dashboard: a running flexmdo study in the browser (subscribes only)"};
  app.require_subcommand(1);
  flexmdo::dds::ParticipantOptions popts;
  flexmdo::dds::add_participant_options(app, popts);
  std::string listen = "127.0.0.1:8787", path;
  double interval_s = 0;
  auto* serve = app.add_subcommand("serve", "serve the page of the live DDS domain until SIGINT/SIGTERM");
  serve->add_option("--listen", listen, "ADDRESS:PORT to serve on (default 127.0.0.1:8787; port 0: any free port)");
  auto* replay = app.add_subcommand("replay", "serve the page of a recording, without DDS");
  replay->add_option("samples", path, "JSON lines of flexmdo-monitor echo (status, progress, summary, load sets)")
      ->required();
  replay->add_option("--listen", listen, "ADDRESS:PORT on loopback (default 127.0.0.1:8787; port 0: any free port)");
  replay->add_option("--interval-s", interval_s, "seconds between samples (0: all at once)")->check(CLI::Range(0.0, 60.0));
  CLI11_PARSE(app, argc, argv);
  popts.super_client = true;  // with a discovery server: hear of every topic, as a watcher must
  popts.name = "flexmdo-dashboard";
  return flexmdo::dds::run_reporting_errors("flexmdo-dashboard", [&] {
    if (*serve) return flexmdo::dashboard::run_serve(popts, listen);
    if (*replay) return flexmdo::dashboard::run_replay(path, listen, interval_s);
    return 0;
  });
}
