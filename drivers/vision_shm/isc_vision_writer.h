/* isc_vision_writer — publishes the ViSP tracker's poses to the isc firmware through
 * POSIX shared memory (record layout: docs/protocols.md, "Vision shared memory").
 * C-compatible; link isc::vision_writer (libisc_vision_writer.a -lrt -lm; no libstdc++ needed).
 *
 * One writer per segment. isc_vision_writer_publish() never blocks and never
 * allocates; a reader never waits for it (seqlock). If the writer dies in the middle
 * of a publish, the next writer to open the segment repairs it. */
#ifndef ISC_VISION_WRITER_H
#define ISC_VISION_WRITER_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct isc_vision_writer isc_vision_writer;

/* A pose a_T_b: translation p (m) and unit quaternion q = (w, x, y, z). */
typedef struct isc_vision_pose {
  double p[3];
  double q[4];
} isc_vision_pose;

enum isc_vision_quality { ISC_VISION_OK = 0, ISC_VISION_DEGRADED = 1, ISC_VISION_LOST = 2 };

/* Creates (or reopens) the segment `name` ("/isc_vision") with permission bits `mode`
 * (e.g. 0640; a world-writable mode is refused). Returns NULL on failure and writes
 * the reason into err (err_size bytes, may be 0). */
isc_vision_writer* isc_vision_writer_open(const char* name, unsigned mode, char* err, size_t err_size);

/* The same, and gives the segment the group `group` (a name, e.g. "isc", or a number as
 * text; NULL or "" keeps the writer's primary group). The firmware reads a 0640 segment
 * only when it is in that group, and accepts it only from the configured writer user and
 * group (docs/deploy.md); the writer must be a member of the group. */
isc_vision_writer* isc_vision_writer_open_group(const char* name, unsigned mode, const char* group, char* err,
                                                size_t err_size);

/* Publishes cMo (object in camera frame) and cMg (gripper in camera frame) captured at
 * capture_time (s, CLOCK_MONOTONIC: see isc_vision_clock_now). Returns 0, or -1 when an
 * argument is NULL, not finite, a quaternion is not unit (|q| off by > 1e-6) or a
 * quality is unknown (nothing is published then). */
int isc_vision_writer_publish(isc_vision_writer* writer, const isc_vision_pose* cMo, int cMo_quality,
                              const isc_vision_pose* cMg, int cMg_quality, double capture_time);

/* Sequence number of the last published sample (0 before the first). */
uint64_t isc_vision_writer_sequence(const isc_vision_writer* writer);

/* Unmaps; removes the segment name when unlink_segment is non-zero. */
void isc_vision_writer_close(isc_vision_writer* writer, int unlink_segment);

/* CLOCK_MONOTONIC in seconds: the firmware's time base for capture_time. */
double isc_vision_clock_now(void);

#ifdef __cplusplus
}
#endif

#endif /* ISC_VISION_WRITER_H */
