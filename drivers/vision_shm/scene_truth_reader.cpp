#include "drivers/vision_shm/scene_truth_reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <stdexcept>

namespace isc::drivers {

namespace st = scene_truth;

std::unique_ptr<SceneTruthReader::Mapping> SceneTruthReader::open(const SceneTruthReaderConfig& config) {
  auto m = std::make_unique<Mapping>();
  try {
    m->segment = SharedMemorySegment::openReadOnly(config.name, config.writer);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) + " (scene truth: is the simulated cell publishing it?)");
  }
  if (m->segment.size() < sizeof(st::Record)) {
    throw std::runtime_error("scene truth shm " + config.name + ": segment smaller than the " +
                             std::to_string(sizeof(st::Record)) + "-byte record");
  }
  const int fd = ::shm_open(config.name.c_str(), O_RDONLY | O_CLOEXEC, 0);
  struct stat info {};
  if (fd >= 0 && ::fstat(fd, &info) == 0) {
    m->device = info.st_dev;
    m->inode = info.st_ino;
  }
  if (fd >= 0) ::close(fd);
  return m;
}

SceneTruthReader::SceneTruthReader(const SceneTruthReaderConfig& config) : config_(config) {
  if (config.maxAttempts < 1 || !(config.quaternionTolerance > 0.0)) {
    throw std::runtime_error("scene truth shm " + config.name +
                             ": maxAttempts must be >= 1 and quaternionTolerance > 0");
  }
  mapping_ = open(config_);
  record_ = static_cast<const st::Record*>(mapping_->segment.data());
}

SceneTruthReader::SceneTruthReader(const SceneTruthReaderConfig& config, const st::Record* record) noexcept
    : config_(config), record_(record) {}

bool SceneTruthReader::reopen() {
  if (!mapping_) return false;
  bool recreated = false;
  const int fd = ::shm_open(config_.name.c_str(), O_RDONLY | O_CLOEXEC, 0);
  if (fd >= 0) {
    struct stat info {};
    recreated = ::fstat(fd, &info) == 0 && (info.st_dev != mapping_->device || info.st_ino != mapping_->inode);
    ::close(fd);
  }
  if (!recreated && !mapping_->segment.truncated()) return false;
  std::unique_ptr<Mapping> fresh = open(config_);  // throws when refused: the caller names it
  mapping_ = std::move(fresh);
  record_ = static_cast<const st::Record*>(mapping_->segment.data());
  reopened_ = true;  // a new segment may count its samples from 1 again
  ++counters_.reopens;
  return true;
}

SceneTruthReading SceneTruthReader::latest() noexcept {
  ++counters_.reads;
  const bool haveSample = last_.status != SceneTruthStatus::kNoSample;
  auto result = [&](SceneTruthStatus status) {
    SceneTruthReading r = last_;
    r.status = (!haveSample && status == SceneTruthStatus::kNoNewSample) ? SceneTruthStatus::kNoSample : status;
    return r;
  };
  auto truncated = [this] { return mapping_ && mapping_->segment.truncated(); };
  if (truncated()) {
    ++counters_.truncated;
    return result(SceneTruthStatus::kUntrusted);
  }
  const std::uint64_t header = record_->header.load(std::memory_order_relaxed);
  st::Words words{};
  int attempts = 0;
  const bool consistent = seqlockRead(*record_, words, config_.maxAttempts, attempts);
  if (truncated()) {  // the copy may have read the zero pages put over a truncated mapping
    ++counters_.truncated;
    return result(SceneTruthStatus::kUntrusted);
  }
  // Created and sized by its writer, not yet stamped (see VisionShmReader::latest).
  if (header == 0 && (!haveSample || reopened_)) {
    ++counters_.notYetWritten;
    return result(SceneTruthStatus::kNoNewSample);
  }
  if (header != st::kHeaderWord) {
    ++counters_.badHeader;
    return result(SceneTruthStatus::kInvalid);
  }
  if (!consistent) {
    ++counters_.busy;
    return result(SceneTruthStatus::kInconsistent);
  }
  if (words[st::kSequence] == 0) return result(SceneTruthStatus::kNoNewSample);  // nothing published yet
  if (haveSample && !reopened_ && words[st::kSequence] == last_.truth.sequence) {
    return result(SceneTruthStatus::kNoNewSample);
  }
  st::Values v;
  switch (st::unpack(words, config_.quaternionTolerance, v)) {
    case st::Validation::kOk: break;
    case st::Validation::kBadChecksum: ++counters_.badChecksum; return result(SceneTruthStatus::kInvalid);
    case st::Validation::kNonFinite: ++counters_.nonFinite; return result(SceneTruthStatus::kInvalid);
    case st::Validation::kNotUnitQuaternion: ++counters_.notUnitQuaternion; return result(SceneTruthStatus::kInvalid);
    case st::Validation::kBadPresence: ++counters_.badPresence; return result(SceneTruthStatus::kInvalid);
  }
  reopened_ = false;
  ++counters_.newSamples;
  last_.status = SceneTruthStatus::kNewSample;
  last_.truth = v;
  return last_;
}

}  // namespace isc::drivers
