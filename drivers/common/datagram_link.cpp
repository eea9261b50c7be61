#include "drivers/common/datagram_link.hpp"

namespace isc::drivers {

void countFrameError(datagram::FrameError e, LinkCounters& c) noexcept {
  switch (e) {
    case datagram::FrameError::badSize: ++c.badSize; break;
    case datagram::FrameError::badMagic: ++c.badMagic; break;
    case datagram::FrameError::badChecksum: ++c.badChecksum; break;
    case datagram::FrameError::badVersion: ++c.badVersion; break;
    case datagram::FrameError::badType: ++c.badType; break;
    case datagram::FrameError::none: break;
  }
}

}  // namespace isc::drivers
