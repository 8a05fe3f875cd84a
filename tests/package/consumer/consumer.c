/* Uses the installed library through its one header: the version it reports is the header's,
 * and a tracker with a simulated glove gives a palm pose within a few seconds. Exit status 0
 * when all holds. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <steadyhand/steadyhand.h>

static int fail(const char* what, sh_tracker* tracker) {
  fprintf(stderr, "%s: %s\n", what, sh_get_last_error_message());
  sh_tracker_destroy(tracker);
  return 1;
}

int main(void) {
  if (sh_get_api_version() != SH_API_VERSION) {
    fprintf(stderr, "library API version %u, header %u\n", sh_get_api_version(), SH_API_VERSION);
    return 1;
  }
  if (strcmp(sh_get_version_string(), SH_VERSION_STRING) != 0) {
    fprintf(stderr, "library %s, header %s\n", sh_get_version_string(), SH_VERSION_STRING);
    return 1;
  }
  sh_tracker_desc desc;
  sh_tracker* tracker = NULL;
  sh_source_id source = 0;
  if (sh_tracker_desc_init(&desc) != SH_OK || sh_tracker_create(&desc, &tracker) != SH_OK) {
    return fail("create", tracker);
  }
  if (sh_tracker_add_source(tracker, "sim:?motion=static", &source) != SH_OK) {
    return fail("add_source", tracker);
  }
  if (sh_tracker_start(tracker) != SH_OK) return fail("start", tracker);
  sh_pose pose;
  memset(&pose, 0, sizeof pose);
  const struct timespec tick = {0, 10 * 1000 * 1000};
  for (int i = 0; i < 500 && pose.flags == 0; ++i) {
    if (sh_tracker_get_segment_pose(tracker, SH_HAND_RIGHT, SH_SEGMENT_PALM, &pose) != SH_OK) {
      return fail("get_segment_pose", tracker);
    }
    nanosleep(&tick, NULL);
  }
  sh_tracker_destroy(tracker);
  if (pose.flags == 0) {
    fprintf(stderr, "no palm pose within 5 s\n");
    return 1;
  }
  printf("consumer: steadyhand %s, palm pose flags 0x%x\n", sh_get_version_string(),
         (unsigned)pose.flags);
  return 0;
}
