#include "drivers/vision_shm/vision_shm_reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace isc::drivers {

namespace vs = vision_shm;

namespace {

/// Maps the segment if it is the configured writer's and large enough; throws otherwise.
std::unique_ptr<VisionMapping> openMapping(const VisionShmReaderConfig& config) {
  auto m = std::make_unique<VisionMapping>();
  try {
    m->segment = SharedMemorySegment::openReadOnly(config.name, config.writer);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) + " (vision: is the tracking process running as the configured writer?)");
  }
  if (m->segment.size() < sizeof(vs::Record)) {
    throw std::runtime_error("vision shm " + config.name + ": segment smaller than the " +
                             std::to_string(sizeof(vs::Record)) + "-byte record");
  }
  struct stat st {};
  const int fd = ::shm_open(config.name.c_str(), O_RDONLY | O_CLOEXEC, 0);
  if (fd >= 0 && ::fstat(fd, &st) == 0) {
    m->device = st.st_dev;
    m->inode = st.st_ino;
  }
  if (fd >= 0) ::close(fd);
  return m;
}

Pose toPose(const vs::PoseValues& v) noexcept {
  Pose pose;
  pose.p = Vec3(v.p[0], v.p[1], v.p[2]);
  pose.R = Quat(v.q[0], v.q[1], v.q[2], v.q[3]).normalized().toRotationMatrix();
  return pose;
}

}  // namespace

VisionShmReader::VisionShmReader(const VisionShmReaderConfig& config) : config_(config) {
  if (config.maxAttempts < 1 || !(config.quaternionTolerance > 0.0)) {
    throw std::runtime_error("vision shm " + config.name + ": maxAttempts must be >= 1 and quaternionTolerance > 0");
  }
  mapping_ = openMapping(config_).release();
  record_ = static_cast<const vs::Record*>(mapping_->segment.data());
  current_.store(mapping_, std::memory_order_release);
}

VisionShmReader::VisionShmReader(const VisionShmReaderConfig& config, const vs::Record* record) noexcept
    : config_(config), record_(record) {}

VisionShmReader::~VisionShmReader() {
  delete mapping_;
  delete pending_.exchange(nullptr);
  delete retired_.exchange(nullptr);
}

std::string VisionShmReader::maintain() {
  delete retired_.exchange(nullptr, std::memory_order_acq_rel);  // the loop has let go of it
  VisionMapping* current = current_.load(std::memory_order_acquire);
  if (current == nullptr || pending_.load(std::memory_order_acquire) != nullptr) return {};
  bool recreated = false;
  struct stat st {};
  const int fd = ::shm_open(config_.name.c_str(), O_RDONLY | O_CLOEXEC, 0);
  if (fd >= 0) {
    recreated = ::fstat(fd, &st) == 0 && (st.st_dev != current->device || st.st_ino != current->inode);
    ::close(fd);
  }
  if (!recreated && !current->segment.truncated()) return {};
  if (fd < 0) return "vision shm " + config_.name + ": gone (" + std::strerror(errno) + ")";
  try {
    std::unique_ptr<VisionMapping> fresh = openMapping(config_);
    if (fresh->inode == current->inode && fresh->device == current->device && !recreated) {
      // Same segment, truncated and not grown back yet: nothing readable to hand over.
      if (fresh->segment.size() < sizeof(vs::Record)) return {};
    }
    current_.store(fresh.get(), std::memory_order_release);
    pending_.store(fresh.release(), std::memory_order_release);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

hal::VisionReading VisionShmReader::latest() noexcept {
  ++counters_.reads;
  if (VisionMapping* fresh = pending_.exchange(nullptr, std::memory_order_acq_rel)) {
    retired_.store(mapping_, std::memory_order_release);
    mapping_ = fresh;
    record_ = static_cast<const vs::Record*>(fresh->segment.data());
    ++counters_.reopens;
    reopened_ = true;  // a new segment counts its samples from 1 again
  }
  const bool haveSample = last_.status != hal::VisionReadStatus::kNoSample;
  auto result = [&](hal::VisionReadStatus status) {
    hal::VisionReading r = last_;
    r.status = (!haveSample && status == hal::VisionReadStatus::kNoNewSample) ? hal::VisionReadStatus::kNoSample : status;
    return r;
  };
  // Truncated under us: the mapping is zero pages now (the first touch after the truncation
  // raised the flag, so look again after reading, before believing what was read).
  auto truncated = [this] { return mapping_ != nullptr && mapping_->segment.truncated(); };
  if (truncated()) {
    ++counters_.truncated;
    return result(hal::VisionReadStatus::kUntrusted);
  }
  const std::uint64_t header = record_->header.load(std::memory_order_relaxed);
  vs::Words words{};
  int attempts = 0;
  const vs::ReadResult rr = vs::readRecord(*record_, words, config_.maxAttempts, attempts);
  if (truncated()) {
    ++counters_.truncated;
    return result(hal::VisionReadStatus::kUntrusted);
  }
  // A segment its writer has created and sized but not yet stamped: between the writer's
  // ftruncate and its first store the record is zero pages. Nothing to read yet, and no
  // reason to call it forged; a zero header after this segment's samples is.
  if (header == 0 && (!haveSample || reopened_)) {
    ++counters_.notYetWritten;
    return result(hal::VisionReadStatus::kNoNewSample);
  }
  if (header != vs::kHeaderWord) {
    ++counters_.badHeader;
    return result(hal::VisionReadStatus::kInvalid);
  }
  counters_.retries += static_cast<std::uint64_t>(attempts - 1);
  if (rr == vs::ReadResult::kBusy) {
    ++counters_.busy;
    return result(hal::VisionReadStatus::kInconsistent);
  }
  if (words[vs::kSequence] == 0) return result(hal::VisionReadStatus::kNoNewSample);  // nothing published yet
  if (haveSample && !reopened_ && words[vs::kSequence] == last_.sample.sequence) {
    return result(hal::VisionReadStatus::kNoNewSample);
  }
  vs::Values v;
  switch (vs::unpack(words, config_.quaternionTolerance, v)) {
    case vs::Validation::kOk: break;
    case vs::Validation::kBadChecksum: ++counters_.badChecksum; return result(hal::VisionReadStatus::kInvalid);
    case vs::Validation::kNonFinite: ++counters_.nonFinite; return result(hal::VisionReadStatus::kInvalid);
    case vs::Validation::kNotUnitQuaternion:
      ++counters_.notUnitQuaternion;
      return result(hal::VisionReadStatus::kInvalid);
    case vs::Validation::kBadQuality: ++counters_.badQuality; return result(hal::VisionReadStatus::kInvalid);
  }
  if (haveSample && (reopened_ || v.sequence < last_.sample.sequence)) ++counters_.writerRestarts;
  reopened_ = false;
  ++counters_.newSamples;
  last_.status = hal::VisionReadStatus::kNewSample;
  last_.sample.cTo = toPose(v.cTo);
  last_.sample.cTg = toPose(v.cTg);
  last_.sample.captureTime = v.captureTime;
  last_.sample.sequence = v.sequence;
  last_.sample.cToQuality = static_cast<hal::PoseQuality>(v.cToQuality);
  last_.sample.cTgQuality = static_cast<hal::PoseQuality>(v.cTgQuality);
  return last_;
}

}  // namespace isc::drivers
