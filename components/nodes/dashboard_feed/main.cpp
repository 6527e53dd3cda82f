// scara_dashboard_feed: the live view's data source (docs/dashboard.md). Subscribes to a running
// deployment like a watcher (it never slows the loop) and writes decimated frames, one JSON object
// per line, to stdout; its log goes to stderr. deploy/dashboard runs it.
// Built on the node skeleton (scara/dds/node_main.hpp): configure → activate → run → stop.
#include <cstdio>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include "feed_node.hpp"
#include "scara/dds/node_main.hpp"
#include "scara/dds/signals.hpp"

namespace {

struct FeedCli {
  scara::dds::CommonOptions common;
  scara::dashboard_feed::Options node;
};

void add_feed_options(CLI::App& app, FeedCli& o) {
  scara::dds::add_common_options(app, o.common, {true, false, false});
  app.add_option("--deadline-fraction", o.node.deadline_fraction,
                 "the plant's --deadline-fraction (a miss is the host's when the plant woke f*T late)")
      ->check(CLI::Range(0.05, 1.0));
  app.add_option("--periods-per-bucket", o.node.periods_per_bucket, "periods decimated into one min/max bucket")
      ->check(CLI::Range(1, 100000));
  app.add_option("--frame-every", o.node.frame_every_s, "seconds between output frames")
      ->check(CLI::Range(0.001, 10.0));
}

int run_feed(FeedCli& o) {
  const scara::dds::NodeConfiguration c = scara::dds::configure(o.common);
  auto& options = o.node;
  options.domain = c.domain;
  options.realtime = c.realtime;
  scara::dashboard_feed::FeedNode node(c.scenario, c.config, options);
  scara::dds::ShutdownGuard shutdown;  // bounds the teardown below (docs/deployment.md)
  spdlog::info("scara_dashboard_feed: domain {}, {} periods a bucket, frames to stdout", options.domain,
               options.periods_per_bucket);
  const auto frames = node.run(stdout);
  spdlog::info("scara_dashboard_feed: {} frames written", frames);
  return shutdown.done(scara::dds::kExitOk);
}

}  // namespace

int main(int argc, char** argv) {
  // stdout carries the frames; every log line goes to stderr.
  spdlog::set_default_logger(spdlog::stderr_logger_mt("scara_dashboard_feed"));
  return scara::dds::node_main<FeedCli>(argc, argv, "scara_dashboard_feed",
                                        "SCARA dashboard feed: decimated live frames of the loop, one JSON line each",
                                        add_feed_options, run_feed);
}
