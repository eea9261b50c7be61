/* A plain C program using the scene-truth writer API (built as C99 and linked with the C
 * linker: a C simulator needs no libstdc++). Usage: scene_truth_c_client SHM_NAME;
 * publishes three truths and leaves the segment for the caller to read. */
#include <stdio.h>

#include "drivers/vision_shm/isc_scene_truth.h"

int main(int argc, char** argv) {
  char err[256];
  isc_scene_truth_writer* w;
  isc_vision_pose cMo = {{0.01, 0.02, 0.9}, {1.0, 0.0, 0.0, 0.0}};
  isc_vision_pose cMg = {{-0.05, 0.03, 0.7}, {0.0, 1.0, 0.0, 0.0}};
  int i;
  if (argc != 2) return 2;
  w = isc_scene_truth_writer_open(argv[1], 0640, NULL, err, sizeof err);
  if (w == NULL) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  for (i = 0; i < 3; ++i) {
    cMo.p[0] += 0.001;
    if (isc_scene_truth_publish(w, &cMo, &cMg, ISC_SCENE_OBJECT | ISC_SCENE_GRIPPER, isc_vision_clock_now()) != 0) {
      isc_scene_truth_writer_close(w, 1);
      return 1;
    }
  }
  isc_scene_truth_writer_close(w, 0);
  return 0;
}
