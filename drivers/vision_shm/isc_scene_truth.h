/* isc_scene_truth — a simulated cell publishes the true poses of the tagged object and
 * gripper in the camera frame through POSIX shared memory, for the ViSP tracker's `sim:`
 * source to render the camera's image from (isc-visp-tracker --source sim:/SHM; record
 * layout: docs/protocols.md, "Scene truth shared memory").
 * C-compatible; link isc::scene_truth (libisc_scene_truth.a -lrt -lm; no libstdc++ needed).
 *
 * One writer per segment. isc_scene_truth_publish() never blocks and never allocates; a
 * reader never waits for it (seqlock). If the writer dies in the middle of a publish,
 * the next writer to open the segment repairs it. */
#ifndef ISC_SCENE_TRUTH_H
#define ISC_SCENE_TRUTH_H

#include <stddef.h>
#include <stdint.h>

#include "drivers/vision_shm/isc_vision_writer.h" /* isc_vision_pose, isc_vision_clock_now */

#ifdef __cplusplus
extern "C" {
#endif

typedef struct isc_scene_truth_writer isc_scene_truth_writer;

/* Presence bits: which tagged bodies are in the scene (an absent one is not rendered). */
enum isc_scene_presence { ISC_SCENE_OBJECT = 1, ISC_SCENE_GRIPPER = 2 };

/* Creates (or reopens) the segment `name` (e.g. "/isc_scene_truth") with permission bits
 * `mode` (e.g. 0640; a world-writable mode is refused) and, when `group` is neither NULL
 * nor "", that group (a name or a number as text: the tracker's, which reads it). Returns
 * NULL on failure and writes the reason into err (err_size bytes, may be 0). */
isc_scene_truth_writer* isc_scene_truth_writer_open(const char* name, unsigned mode, const char* group, char* err,
                                                    size_t err_size);

/* Publishes cMo (object in the camera frame) and cMg (gripper in the camera frame), true
 * at scene_time (s, CLOCK_MONOTONIC: isc_vision_clock_now(); a lock-step simulator may
 * publish its simulated time, which the tracker then stamps its frames with), and which
 * of them are in the scene (ISC_SCENE_OBJECT | ISC_SCENE_GRIPPER). Returns 0, or -1 when
 * an argument is NULL or not finite, a quaternion is not unit (|q| off by > 1e-6) or
 * `present` has other bits (nothing is published then). */
int isc_scene_truth_publish(isc_scene_truth_writer* writer, const isc_vision_pose* cMo, const isc_vision_pose* cMg,
                            unsigned present, double scene_time);

/* Sequence number of the last published sample (0 before the first). */
uint64_t isc_scene_truth_sequence(const isc_scene_truth_writer* writer);

/* Unmaps; removes the segment name when unlink_segment is non-zero. */
void isc_scene_truth_writer_close(isc_scene_truth_writer* writer, int unlink_segment);

#ifdef __cplusplus
}
#endif

#endif /* ISC_SCENE_TRUTH_H */
