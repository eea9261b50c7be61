/* A plain C program using the vision writer API (built as C99 and linked with the C
 * linker, proving a C client needs no libstdc++). Usage: c_client SHM_NAME; publishes
 * three samples and leaves the segment for the caller to read. */
#include <stdio.h>

#include "drivers/vision_shm/isc_vision_writer.h"

int main(int argc, char** argv) {
  char err[256];
  isc_vision_writer* w;
  isc_vision_pose cMo = {{0.01, 0.02, 0.6}, {1.0, 0.0, 0.0, 0.0}};
  isc_vision_pose cMg = {{-0.05, 0.03, 0.45}, {0.0, 1.0, 0.0, 0.0}};
  int i;
  if (argc != 2) return 2;
  w = isc_vision_writer_open(argv[1], 0640, err, sizeof err);
  if (w == NULL) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  for (i = 0; i < 3; ++i) {
    cMo.p[0] += 0.001;
    if (isc_vision_writer_publish(w, &cMo, ISC_VISION_OK, &cMg, ISC_VISION_DEGRADED, isc_vision_clock_now()) != 0) {
      isc_vision_writer_close(w, 1);
      return 1;
    }
  }
  isc_vision_writer_close(w, 0);
  return isc_vision_writer_sequence(NULL) == 0 ? 0 : 1;
}
