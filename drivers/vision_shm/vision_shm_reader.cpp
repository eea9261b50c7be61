#include "drivers/vision_shm/vision_shm_reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace isc::drivers {

namespace vs = vision_shm;

VisionShmReader::VisionShmReader(const VisionShmReaderConfig& config) : config_(config) {
  const std::string& name = config.name;
  if (config.maxAttempts < 1 || !(config.quaternionTolerance > 0.0)) {
    throw std::runtime_error("vision shm " + name + ": maxAttempts must be >= 1 and quaternionTolerance > 0");
  }
  const int fd = ::shm_open(name.c_str(), O_RDONLY | O_CLOEXEC, 0);
  if (fd < 0) {
    throw std::runtime_error("vision shm " + name + ": shm_open failed: " + std::strerror(errno) +
                             " (is the vision process running?)");
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || static_cast<std::size_t>(st.st_size) < sizeof(vs::Record)) {
    ::close(fd);
    throw std::runtime_error("vision shm " + name + ": segment smaller than the " + std::to_string(sizeof(vs::Record)) +
                             "-byte record");
  }
  if ((st.st_mode & S_IWOTH) != 0) {
    ::close(fd);
    throw std::runtime_error("vision shm " + name + ": refusing a world-writable segment");
  }
  void* p = ::mmap(nullptr, sizeof(vs::Record), PROT_READ, MAP_SHARED, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) throw std::runtime_error("vision shm " + name + ": mmap failed: " + std::strerror(errno));
  record_ = static_cast<const vs::Record*>(p);
}

VisionShmReader::~VisionShmReader() {
  if (record_ != nullptr) ::munmap(const_cast<vs::Record*>(record_), sizeof(vs::Record));
}

namespace {
Pose toPose(const vs::PoseValues& v) noexcept {
  Pose pose;
  pose.p = Vec3(v.p[0], v.p[1], v.p[2]);
  pose.R = Quat(v.q[0], v.q[1], v.q[2], v.q[3]).normalized().toRotationMatrix();
  return pose;
}
}  // namespace

hal::VisionReading VisionShmReader::latest() noexcept {
  ++counters_.reads;
  const bool haveSample = last_.status != hal::VisionReadStatus::noSample;
  auto result = [&](hal::VisionReadStatus status) {
    hal::VisionReading r = last_;
    r.status = (!haveSample && status == hal::VisionReadStatus::noNewSample) ? hal::VisionReadStatus::noSample : status;
    return r;
  };
  if (record_->header.load(std::memory_order_relaxed) != vs::kHeaderWord) {
    ++counters_.badHeader;
    return result(hal::VisionReadStatus::invalid);
  }
  vs::Words words{};
  int attempts = 0;
  const vs::ReadResult rr = vs::readRecord(*record_, words, config_.maxAttempts, attempts);
  counters_.retries += static_cast<std::uint64_t>(attempts - 1);
  if (rr == vs::ReadResult::busy) {
    ++counters_.busy;
    return result(hal::VisionReadStatus::inconsistent);
  }
  if (words[vs::kSequence] == 0) return result(hal::VisionReadStatus::noNewSample);  // nothing published yet
  if (haveSample && words[vs::kSequence] == last_.sample.sequence) return result(hal::VisionReadStatus::noNewSample);
  vs::Values v;
  switch (vs::unpack(words, config_.quaternionTolerance, v)) {
    case vs::Validation::ok: break;
    case vs::Validation::badChecksum: ++counters_.badChecksum; return result(hal::VisionReadStatus::invalid);
    case vs::Validation::nonFinite: ++counters_.nonFinite; return result(hal::VisionReadStatus::invalid);
    case vs::Validation::notUnitQuaternion:
      ++counters_.notUnitQuaternion;
      return result(hal::VisionReadStatus::invalid);
    case vs::Validation::badQuality: ++counters_.badQuality; return result(hal::VisionReadStatus::invalid);
  }
  if (haveSample && v.sequence < last_.sample.sequence) ++counters_.writerRestarts;
  ++counters_.newSamples;
  last_.status = hal::VisionReadStatus::newSample;
  last_.sample.cTo = toPose(v.cTo);
  last_.sample.cTg = toPose(v.cTg);
  last_.sample.captureTime = v.captureTime;
  last_.sample.sequence = v.sequence;
  last_.sample.cToQuality = static_cast<hal::PoseQuality>(v.cToQuality);
  last_.sample.cTgQuality = static_cast<hal::PoseQuality>(v.cTgQuality);
  return last_;
}

}  // namespace isc::drivers
