// isc-vision-sim --name SHM_NAME --duration S [--rate HZ]
// Publishes a slowly moving object pose cMo and gripper pose cMg (camera frame) into
// the shared-memory record until the duration has elapsed (exit 0), using only the C
// API of drivers/vision_shm/isc_vision_writer.h. Bad arguments exit 2.
// isc-vision-sim --name SHM_NAME --scene SCENE_SHM [--group G] [--duration S]
// Relays a simulated cell's camera view instead (scene_relay.hpp), until SIGTERM/SIGINT.
#include <time.h>

#include <cerrno>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "drivers/vision_shm/isc_vision_writer.h"
#include "tools/common/command_line.hpp"
#include "tools/vision_sim/scene_relay.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

/// Rotation of angle a (rad) about unit axis (x, y, z) as a quaternion w, x, y, z.
void axisAngle(double a, double x, double y, double z, double q[4]) {
  q[0] = std::cos(0.5 * a);
  q[1] = x * std::sin(0.5 * a);
  q[2] = y * std::sin(0.5 * a);
  q[3] = z * std::sin(0.5 * a);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Publishes a slowly moving simulated cMo and cMg through the vision writer library (C API)."};
  isc::cli::configure(app, "isc-vision-sim",
                      "With --scene, relays the camera view a simulated cell publishes (isc-cell --scene-truth)\n"
                      "until --duration or SIGTERM/SIGINT: the bench's vision process without ViSP.\n"
                      "Exit codes: 0 published for the whole duration (or until the signal); 1 a segment could\n"
                      "not be opened or a publish was refused; 2 bad arguments.");
  std::string name;
  double duration = 0.0;
  double rate = 30.0;
  app.add_option("--name", name, "Shared-memory segment, e.g. /isc_vision")->required();
  auto* durationOption = app.add_option("--duration", duration, "Seconds to publish for (required without --scene)")
                             ->check(isc::cli::positive());
  std::string scene;
  std::string group;
  app.add_option("--scene", scene, "Relay this scene truth segment (e.g. /isc_scene_truth) instead");
  app.add_option("--group", group, "The vision segment's group (a name or number; default the process's)");
  app.add_option("--rate", rate, "Samples per second (default 30, at most 1000)")
      ->check(isc::cli::positive() & CLI::Range(0.0, 1000.0));
  if (const auto code = isc::cli::parse(app, argc, argv)) return *code;
  if (scene.empty() && durationOption->count() == 0) {
    std::fprintf(stderr, "isc-vision-sim: --duration is required (without --scene)\n%s", app.help().c_str());
    return isc::cli::kExitUsage;
  }
  if (!scene.empty()) {
    std::signal(SIGTERM, onSignal);
    std::signal(SIGINT, onSignal);
    isc::vision_sim::SceneRelayOptions o;
    o.scene = scene;
    o.name = name;
    o.group = group;
    o.duration = duration;
    return isc::vision_sim::relayScene(o, g_stop);
  }

  char err[256] = {};
  isc_vision_writer* writer = isc_vision_writer_open(name.c_str(), 0640, err, sizeof(err));
  if (writer == nullptr) {
    std::fprintf(stderr, "isc-vision-sim: %s\n", err);
    return 1;
  }

  const double start = isc_vision_clock_now();
  const double period = 1.0 / rate;
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * period;
    if (t > duration) break;
    // Object 0.6 m in front of the camera, drifting on a 2 cm circle, turning slowly.
    isc_vision_pose cMo{};
    cMo.p[0] = 0.02 * std::cos(0.2 * t);
    cMo.p[1] = 0.02 * std::sin(0.2 * t);
    cMo.p[2] = 0.60;
    axisAngle(0.1 * std::sin(0.1 * t), 0.0, 0.0, 1.0, cMo.q);
    // Gripper approaching from 0.45 m to 0.55 m depth, slightly tilted.
    isc_vision_pose cMg{};
    cMg.p[0] = -0.05 + 0.01 * std::sin(0.3 * t);
    cMg.p[1] = 0.03;
    cMg.p[2] = 0.45 + 0.1 * (1.0 - std::exp(-0.05 * t));
    axisAngle(0.2, 1.0, 0.0, 0.0, cMg.q);
    if (isc_vision_writer_publish(writer, &cMo, ISC_VISION_OK, &cMg, ISC_VISION_OK, start + t) != 0) {
      std::fprintf(stderr, "isc-vision-sim: publish refused\n");
      isc_vision_writer_close(writer, 0);
      return 1;
    }
    const long ns = next.tv_nsec + static_cast<long>(period * 1e9);
    next.tv_sec += ns / 1000000000L;
    next.tv_nsec = ns % 1000000000L;
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
    }
  }
  std::printf("isc-vision-sim: published %llu samples to %s\n",
              static_cast<unsigned long long>(isc_vision_writer_sequence(writer)), name.c_str());
  isc_vision_writer_close(writer, 0);
  return 0;
}
