/*
 * steadyhand — drift-free IMU hand tracking.
 * SPDX-License-Identifier: MIT
 *
 * This is the whole public C API. It is pure C99; the library behind it is C++17.
 *
 * Conventions used throughout (see docs/frames.md):
 *   - Quaternions are Hamilton, stored x, y, z, w. An orientation maps body to the reference
 *     frame: v_ref = q (x) v_body (x) q*.
 *   - Units: seconds (s), nanoseconds (ns), metres (m), radians (rad), rad/s, m/s^2, microtesla.
 *     Field and parameter names carry their unit as a suffix.
 *   - Every function returns an sh_result unless stated otherwise. SH_OK is 0, errors are
 *     negative, a few success codes are positive (see SH_SUCCEEDED). After a failure, a
 *     per-thread message with the details is available from sh_get_last_error_message().
 *   - No exception, abort or assert crosses this API. Every enum is 32 bits wide.
 *   - Thread safety is stated per function. "Any thread" functions may be called concurrently
 *     with everything, including each other. "Configuration" functions on one tracker must not
 *     be called concurrently with each other (serialise them, e.g. on the engine's main
 *     thread); they may run concurrently with the "any thread" reads.
 *   - Boundary structs that may grow start with `uint32_t struct_size`, which the caller sets to
 *     sizeof(the struct it was compiled with) (the *_init macros do it). Structs grow only by
 *     appending fields. The library accepts any struct_size from the struct's first released
 *     layout (its minimum, docs/abi.md) up: it reads an input struct for at most struct_size
 *     bytes, a missing tail (an older caller) taken as the defaults and an unknown tail (a
 *     newer caller) ignored; it writes at most struct_size bytes of an output struct and sets
 *     struct_size to the bytes written. Below the minimum: SH_ERROR_STRUCT_SIZE, no effect.
 *     Layouts are pinned by docs/abi.md and tests.
 *   - Handles (sh_tracker*, sh_filter*, sh_recording*, sh_cube_task*) are checked by every call,
 *     where detectable. Detected: NULL, a pointer that sh_tracker_create / sh_filter_create /
 *     sh_recording_open / sh_cube_task_create did not return (or a handle of another kind), and
 *     a destroyed handle: SH_ERROR_INVALID_HANDLE, the message saying "NULL" or "not a live ...
 *     handle"; sh_tracker_is_running returns 0 and the destroy functions do nothing. The
 *     library keeps a registry of live handles and looks a handle up there before it reads the
 *     memory behind it, so a destroyed handle is never dereferenced.
 *     Not detectable: a destroyed handle whose address the allocator has since given to a new
 *     handle of the same kind (it then names the new object), and a call on a handle that
 *     runs concurrently with its destroy on another thread (undefined behaviour: destroy must
 *     be the last call). At most SH_MAX_HANDLES trackers, filters, recordings and cube tasks
 *     are live at once.
 *
 * Tracker states and what may be called in each:
 *
 *   call                          | STOPPED | RUNNING
 *   ------------------------------+---------+---------
 *   add_source / remove_source    |   yes   |   yes (the source starts / stops at once)
 *   bind_channel                  |   yes   |   yes
 *   start                         |   yes   |   SH_ERROR_INVALID_STATE
 *   stop                          |   SH_ERROR_INVALID_STATE | yes
 *   step_source                   |   SH_ERROR_INVALID_STATE | yes
 *   pose, state and status reads  |   yes (last values, flagged stale) | yes
 *   calibrate_flat_hand           |   SH_ERROR_INVALID_STATE | yes
 *   align_heading_to_rigid_body   |   SH_ERROR_INVALID_STATE | yes
 *   other calibration calls       |   yes   |   yes
 *   set_filter_params             |   yes   |   SH_ERROR_INVALID_STATE
 *   start / stop_recording        |   yes   |   yes
 *   destroy                       |   yes   |   yes (stops first)
 */
#ifndef STEADYHAND_H
#define STEADYHAND_H

/* The header is laid out by hand (one comment column per struct, the documentation blocks as
 * written); tools/format.sh leaves it alone. It keeps the 100-column limit. */
/* clang-format off */

#include <stddef.h>
#include <stdint.h>

#include "steadyhand/steadyhand_version.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------------
 * Export and calling convention
 * ------------------------------------------------------------------------------------------- */

#if defined(_WIN32)
#  if defined(SH_BUILDING)
#    define SH_API __declspec(dllexport)
#  elif defined(SH_STATIC)
#    define SH_API
#  else
#    define SH_API __declspec(dllimport)
#  endif
#  define SH_CALL __cdecl
#else
#  if defined(SH_BUILDING)
#    define SH_API __attribute__((visibility("default")))
#  else
#    define SH_API
#  endif
#  define SH_CALL
#endif

/* ---------------------------------------------------------------------------------------------
 * Versions
 * ------------------------------------------------------------------------------------------- */

/** Packs an API version: major in the high 16 bits, minor in the low 16 bits. */
#define SH_MAKE_API_VERSION(major, minor) ((((uint32_t)(major)) << 16) | ((uint32_t)(minor)))
/** The API version this header describes. Put it in sh_tracker_desc::api_version. */
#define SH_API_VERSION SH_MAKE_API_VERSION(SH_VERSION_MAJOR, SH_VERSION_MINOR)
#define SH_API_VERSION_MAJOR(v) (((uint32_t)(v)) >> 16)
#define SH_API_VERSION_MINOR(v) (((uint32_t)(v)) & 0xFFFFu)

/**
 * @return the API version of the loaded library (SH_MAKE_API_VERSION form).
 * @thread_safety any thread. @since 0.1
 */
SH_API uint32_t SH_CALL sh_get_api_version(void);

/**
 * @return the library version as "MAJOR.MINOR.PATCH", a static string.
 * @pointer_lifetime static; never freed. @thread_safety any thread. @since 0.1
 */
SH_API const char* SH_CALL sh_get_version_string(void);

/* ---------------------------------------------------------------------------------------------
 * Results and errors
 * ------------------------------------------------------------------------------------------- */

typedef enum sh_result {
  SH_OK = 0,
  /** Success: sh_tracker_poll_event found no event. */
  SH_EVENT_UNAVAILABLE = 1,
  /** A pointer, enum value, number or string argument is invalid (NULL, out of range). */
  SH_ERROR_INVALID_ARGUMENT = -1,
  /** The handle is NULL, was not returned by this library's create function of its kind, or
   *  was destroyed (see "Handles" above). */
  SH_ERROR_INVALID_HANDLE = -2,
  /** A struct's struct_size is smaller than the oldest supported layout. */
  SH_ERROR_STRUCT_SIZE = -3,
  /** The caller's api_version has another major version, or a newer minor one. */
  SH_ERROR_VERSION_MISMATCH = -4,
  /** No such source, channel, file, or calibration entry. */
  SH_ERROR_NOT_FOUND = -5,
  /** The caller's array is too small; the count needed was written. */
  SH_ERROR_SIZE_INSUFFICIENT = -6,
  /** The operation is not supported by this build, source, device or firmware. */
  SH_ERROR_UNSUPPORTED = -7,
  /** An OS or device failure (port, socket, hang-up). */
  SH_ERROR_DEVICE = -8,
  SH_ERROR_OUT_OF_MEMORY = -9,
  /** A bug in steadyhand (an internal exception was caught). Please report the message. */
  SH_ERROR_INTERNAL = -10,
  /** The call is not allowed in the tracker's current state (see the table above). */
  SH_ERROR_INVALID_STATE = -11,
  /** A source URI is malformed, or has an unknown key or a bad value (the message names it). */
  SH_ERROR_URI = -12,
  /** A source URI names a scheme that this build does not know. */
  SH_ERROR_UNKNOWN_SCHEME = -13,
  /** A file could not be opened, read or written. */
  SH_ERROR_IO = -14,
  /** A file or packet has malformed content. */
  SH_ERROR_FORMAT = -15,
  /** Reserved: no call of this version returns it (a source that stops answering is
   *  SH_SOURCE_DISCONNECTED, and reconnects). */
  SH_ERROR_TIMEOUT = -16,
  /** There are no data yet (the filter has not initialised, nothing bound, no sample). */
  SH_ERROR_NOT_READY = -17,
  /** A fixed capacity (sources, channels, live handles) is exhausted. */
  SH_ERROR_LIMIT = -18,
  SH_RESULT_MAX_ENUM = 0x7FFFFFFF
} sh_result;

#define SH_SUCCEEDED(r) ((r) >= 0)
#define SH_FAILED(r) ((r) < 0)

/**
 * @return a static English name for a result code ("SH_ERROR_URI"); "unknown result" otherwise.
 * @pointer_lifetime static. @thread_safety any thread. @since 0.1
 */
SH_API const char* SH_CALL sh_result_string(sh_result result);

/**
 * @return the detail message of the last failing call on this thread ("" if none).
 * @pointer_lifetime valid until the next steadyhand call on this thread fails.
 * @thread_safety any thread (each thread has its own message). @since 0.1
 */
SH_API const char* SH_CALL sh_get_last_error_message(void);

/* ---------------------------------------------------------------------------------------------
 * Basic types, frames and numbering
 * ------------------------------------------------------------------------------------------- */

typedef struct sh_vec3 {
  float x, y, z;
} sh_vec3;

typedef struct sh_quat {
  float x, y, z, w;
} sh_quat;

typedef enum sh_hand {
  SH_HAND_LEFT = 0,
  SH_HAND_RIGHT = 1,
  SH_HAND_COUNT = 2,
  SH_HAND_MAX_ENUM = 0x7FFFFFFF
} sh_hand;

/** Hand segments: the OpenXR hand joints. Each joint's frame: origin at the joint, -Z along
 *  the bone toward the fingertip, +Y out of the back of the hand. */
typedef enum sh_segment {
  SH_SEGMENT_NONE = -1,
  SH_SEGMENT_PALM = 0,
  SH_SEGMENT_WRIST = 1,
  SH_SEGMENT_THUMB_METACARPAL = 2,
  SH_SEGMENT_THUMB_PROXIMAL = 3,
  SH_SEGMENT_THUMB_DISTAL = 4,
  SH_SEGMENT_THUMB_TIP = 5,
  SH_SEGMENT_INDEX_METACARPAL = 6,
  SH_SEGMENT_INDEX_PROXIMAL = 7,
  SH_SEGMENT_INDEX_INTERMEDIATE = 8,
  SH_SEGMENT_INDEX_DISTAL = 9,
  SH_SEGMENT_INDEX_TIP = 10,
  SH_SEGMENT_MIDDLE_METACARPAL = 11,
  SH_SEGMENT_MIDDLE_PROXIMAL = 12,
  SH_SEGMENT_MIDDLE_INTERMEDIATE = 13,
  SH_SEGMENT_MIDDLE_DISTAL = 14,
  SH_SEGMENT_MIDDLE_TIP = 15,
  SH_SEGMENT_RING_METACARPAL = 16,
  SH_SEGMENT_RING_PROXIMAL = 17,
  SH_SEGMENT_RING_INTERMEDIATE = 18,
  SH_SEGMENT_RING_DISTAL = 19,
  SH_SEGMENT_RING_TIP = 20,
  SH_SEGMENT_LITTLE_METACARPAL = 21,
  SH_SEGMENT_LITTLE_PROXIMAL = 22,
  SH_SEGMENT_LITTLE_INTERMEDIATE = 23,
  SH_SEGMENT_LITTLE_DISTAL = 24,
  SH_SEGMENT_LITTLE_TIP = 25,
  SH_SEGMENT_COUNT = 26,
  SH_SEGMENT_MAX_ENUM = 0x7FFFFFFF
} sh_segment;

/**
 * @return the lowercase OpenXR suffix of a segment ("index_proximal"), or NULL if out of range.
 * @pointer_lifetime static. @thread_safety any thread. @since 0.1
 */
SH_API const char* SH_CALL sh_segment_name(sh_segment segment);

/**
 * Looks a segment up by its lowercase name. @errors SH_ERROR_INVALID_ARGUMENT (NULL),
 * SH_ERROR_NOT_FOUND (unknown name). @thread_safety any thread. @since 0.1
 */
SH_API sh_result SH_CALL sh_segment_from_name(const char* name, sh_segment* out_segment);

/** Coordinate conventions of poses handed out. */
typedef enum sh_convention {
  /** Right-handed, Y up: x east, y up, z south (-Z is magnetic north before heading
   *  alignment). Godot, OpenXR and Motive use it. */
  SH_CONVENTION_RIGHT_HANDED_Y_UP = 0,
  /** Unity: left-handed, Y up, the same axes with Z mirrored: position (x, y, -z),
   *  quaternion (-x, -y, z, w) of the right-handed one. */
  SH_CONVENTION_UNITY = 1,
  /** ENU earth frame: x east, y north, z up (right-handed), as IMU datasets use. */
  SH_CONVENTION_ENU = 2,
  SH_CONVENTION_MAX_ENUM = 0x7FFFFFFF
} sh_convention;

/** Orientation-correction modes. */
typedef enum sh_filter_mode {
  /** Gyro integration only: no bias estimation, no corrections (the paper's Fig. 11). */
  SH_FILTER_MODE_OFF = 0,
  /** The seed paper's algorithm, Eqs. 2-16 as written. */
  SH_FILTER_MODE_PAPER = 1,
  /** steadyhand's refinement, the default (rate-independent gains, heading-only magnetic
   *  correction, disturbance rejection, bias during motion); see docs/filter.md. */
  SH_FILTER_MODE_IMPROVED = 2,
  SH_FILTER_MODE_MAX_ENUM = 0x7FFFFFFF
} sh_filter_mode;

/* ---------------------------------------------------------------------------------------------
 * Poses
 * ------------------------------------------------------------------------------------------- */

typedef enum sh_pose_flags {
  SH_POSE_ORIENTATION_VALID = 1u << 0,
  SH_POSE_POSITION_VALID = 1u << 1,
  /** The orientation comes from a sensor measuring this segment (or one rigidly attached). */
  SH_POSE_ORIENTATION_TRACKED = 1u << 2,
  /** The position comes from a live position channel (not the configured anchor). */
  SH_POSE_POSITION_TRACKED = 1u << 3,
  /** The pose is inferred (coupling rule or rest pose), not measured directly. */
  SH_POSE_INFERRED = 1u << 4,
  /** A channel this pose depends on has not delivered a sample within the stale timeout;
   *  the last value is held. */
  SH_POSE_STALE = 1u << 5,
  SH_POSE_FLAGS_MAX_ENUM = 0x7FFFFFFF
} sh_pose_flags;

/** One segment's pose. 48 bytes; layout pinned (docs/abi.md). */
typedef struct sh_pose {
  sh_vec3 position_m;   /**< joint origin, metres, in the tracker's convention */
  sh_quat orientation;  /**< joint frame -> reference frame, in the tracker's convention */
  uint32_t flags;       /**< sh_pose_flags */
  int64_t timestamp_ns; /**< sample time on the tracker's clock (newest input used) */
  uint64_t sequence;    /**< increases whenever an input of this pose changed */
} sh_pose;

typedef enum sh_hand_flags {
  /** The index finger is flexed (the flex event hysteresis state). */
  SH_HAND_INDEX_FLEXED = 1u << 0,
  /** At least one channel is bound to this hand. */
  SH_HAND_ACTIVE = 1u << 1,
  SH_HAND_FLAGS_MAX_ENUM = 0x7FFFFFFF
} sh_hand_flags;

/** A whole hand read from one consistent snapshot. */
typedef struct sh_hand_pose {
  sh_pose segments[SH_SEGMENT_COUNT]; /**< indexed by sh_segment */
  int64_t timestamp_ns;               /**< newest input sample time */
  float index_flexion_rad;            /**< index MCP + PIP flexion, 0 = straight */
  uint32_t flags;                     /**< sh_hand_flags */
} sh_hand_pose;

/* ---------------------------------------------------------------------------------------------
 * Logging
 * ------------------------------------------------------------------------------------------- */

typedef enum sh_log_level {
  SH_LOG_DEBUG = 0,
  SH_LOG_INFO = 1,
  SH_LOG_WARNING = 2,
  SH_LOG_ERROR = 3,
  SH_LOG_NONE = 4,
  SH_LOG_LEVEL_MAX_ENUM = 0x7FFFFFFF
} sh_log_level;

/**
 * Log callback. Called on the calling thread or on a driver thread, possibly concurrently from
 * several driver threads: it must be thread safe and must not call back into steadyhand
 * configuration functions. Bindings should only enqueue. @pointer_lifetime message is valid
 * only during the call.
 */
typedef void(SH_CALL* sh_log_fn)(void* user, sh_log_level level, const char* message);

/* ---------------------------------------------------------------------------------------------
 * Tracker lifecycle
 * ------------------------------------------------------------------------------------------- */

typedef struct sh_tracker sh_tracker;
/** Live trackers, standalone filters and cube tasks together, per process (see "Handles" above). */
#define SH_MAX_HANDLES 4096
typedef uint32_t sh_source_id;
typedef uint32_t sh_channel_id;
#define SH_INVALID_ID 0xFFFFFFFFu

/** Flags of sh_tracker_desc::flags. Unknown bits are refused (SH_ERROR_INVALID_ARGUMENT). */
typedef enum sh_tracker_flags {
  /**
   * Every IMU channel also runs SH_FILTER_MODE_PAPER and SH_FILTER_MODE_IMPROVED alongside
   * (SH_FILTER_MODE_OFF always runs), on the same samples and parameters, so that
   * sh_tracker_get_hand_pose_in_mode can show the hand in any mode at once (the demo's three
   * panes, comparisons). Costs two more filter updates per IMU sample. @since 0.2
   */
  SH_TRACKER_COMPARE_MODES = 1u << 0,
  SH_TRACKER_FLAGS_MAX_ENUM = 0x7FFFFFFF
} sh_tracker_flags;

/** Tracker descriptor. 40 bytes on 64-bit platforms; layout pinned (docs/abi.md). */
typedef struct sh_tracker_desc {
  uint32_t struct_size;         /**< sizeof(sh_tracker_desc) */
  uint32_t api_version;         /**< SH_API_VERSION */
  sh_convention convention;     /**< convention of every pose handed out */
  sh_filter_mode filter_mode;   /**< correction mode of every IMU channel */
  uint32_t flags;               /**< sh_tracker_flags (0.1: reserved, set 0) */
  sh_log_level log_level;       /**< least severe level delivered to log_callback */
  sh_log_fn log_callback;       /**< may be NULL (then STEADYHAND_DEBUG=1 logs to stderr) */
  void* log_user;               /**< passed to log_callback */
} sh_tracker_desc;

/**
 * Fills the first struct_size bytes of a descriptor with defaults: struct_size, SH_API_VERSION,
 * SH_CONVENTION_RIGHT_HANDED_Y_UP, SH_FILTER_MODE_IMPROVED (the best-measured mode,
 * bench/RESULTS.md), SH_LOG_WARNING, no callback. Call it through the sh_tracker_desc_init
 * macro, which passes sizeof the caller's struct.
 * @errors SH_ERROR_INVALID_ARGUMENT (NULL), SH_ERROR_STRUCT_SIZE (below the minimum; nothing
 *         written). @thread_safety any thread. @since 0.2
 */
SH_API sh_result SH_CALL sh_tracker_desc_init_sized(sh_tracker_desc* desc, uint32_t struct_size);

/**
 * The 0.1 form, for bindings that cannot use the macro: fills the struct's first released
 * layout (40 bytes, whatever the library's size), so it is safe with a struct of any version.
 * @errors SH_ERROR_INVALID_ARGUMENT (NULL). @thread_safety any thread. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_desc_init(sh_tracker_desc* desc);
/** sh_tracker_desc_init(&desc): the defaults, for the struct as the caller was compiled. */
#define sh_tracker_desc_init(desc) \
  sh_tracker_desc_init_sized((desc), (uint32_t)sizeof(*(desc)))

/**
 * Creates a tracker in state STOPPED with no sources.
 * @param desc  descriptor (read during the call only).
 * @param out_tracker  receives the handle; set to NULL on failure.
 * @errors SH_ERROR_INVALID_ARGUMENT (NULL pointer, enum out of range), SH_ERROR_STRUCT_SIZE,
 *         SH_ERROR_VERSION_MISMATCH, SH_ERROR_OUT_OF_MEMORY, SH_ERROR_LIMIT (SH_MAX_HANDLES
 *         trackers and filters are live).
 * @thread_safety any thread. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_create(const sh_tracker_desc* desc, sh_tracker** out_tracker);

/**
 * Stops every source, joins every thread of the tracker, closes a running recording (as
 * sh_tracker_stop_recording) and frees it; running sources need no sh_tracker_stop first.
 * After it returns no thread of the tracker is left and the log callback is never called
 * again. NULL and a handle that is not live (never created, already destroyed) are no-ops.
 * @thread_safety configuration; no other call on this tracker may be running or follow.
 * @since 0.1
 */
SH_API void SH_CALL sh_tracker_destroy(sh_tracker* tracker);

/**
 * Opens a source from a URI (grammar and keys: docs/uris.md), e.g. "sim:",
 * "sim:?motion=flex&rate_hz=200", "yost:/dev/ttyACM0?segment=palm", "natnet://127.0.0.1",
 * "replay:session.shrec". The URI is validated now; devices are opened when the source starts
 * (at sh_tracker_start, or at once if the tracker is running). The source's channels exist
 * when this returns if the source knows them up front (sim, replay), otherwise they appear
 * when the device is identified.
 * @param out_source  receives the source id (SH_INVALID_ID on failure); may be NULL.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (NULL), SH_ERROR_UNKNOWN_SCHEME
 *         (a scheme this build does not know, its driver not built in included: the message
 *         lists the known ones), SH_ERROR_URI (names the key or part), SH_ERROR_LIMIT (more
 *         than SH_MAX_SOURCES, or than SH_MAX_CHANNELS channels), SH_ERROR_IO /
 *         SH_ERROR_FORMAT (replay: the file cannot be read / is not a recording this library
 *         reads). A failed call adds nothing.
 * @thread_safety configuration. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_add_source(sh_tracker* tracker, const char* uri,
                                               sh_source_id* out_source);

/**
 * Stops a source (joining its thread) and removes it and its channels. Poses that used its
 * channels become invalid.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_NOT_FOUND. @thread_safety configuration. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_remove_source(sh_tracker* tracker, sh_source_id source);

/**
 * Starts every source's driver thread (STOPPED -> RUNNING). Returns at once; devices that
 * cannot be opened report it in their status and retry.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_STATE (already running).
 * @thread_safety configuration. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_start(sh_tracker* tracker);

/**
 * Stops and joins every driver thread (RUNNING -> STOPPED). Poses keep their last values.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_STATE (not running).
 * @thread_safety configuration. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_stop(sh_tracker* tracker);

/**
 * Steps a stepped source — a recording added as "replay:FILE?speed=step", which has no thread
 * of its own and does nothing until stepped — by up to max_samples samples, on the calling
 * thread. Each sample goes through the same filters, pose store, events and recorder as a
 * live one, before the call returns: step by 1 and read the poses and events to see every
 * recorded sample, in the same order with the same results on every run. Records between
 * samples (channels, calibration) take effect on the way.
 * @param out_samples receives the number of samples pushed (may be NULL): fewer than
 *        max_samples only at the recording's end, 0 once it has finished (the source is then
 *        SH_SOURCE_FINISHED and SH_EVENT_SOURCE_FINISHED was queued).
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_STATE (tracker not running),
 *         SH_ERROR_NOT_FOUND (no such source), SH_ERROR_UNSUPPORTED (the source is not a
 *         stepped one), SH_ERROR_IO / SH_ERROR_FORMAT (the file failed; the source is FAILED).
 * @thread_safety configuration. @since 0.2
 */
SH_API sh_result SH_CALL sh_tracker_step_source(sh_tracker* tracker, sh_source_id source,
                                                uint32_t max_samples, uint32_t* out_samples);

/** @return 1 if the tracker is RUNNING, 0 if STOPPED or the handle is not live (NULL, never
 *  created, destroyed).
 *  @thread_safety any thread. @since 0.1 */
SH_API int SH_CALL sh_tracker_is_running(const sh_tracker* tracker);

/**
 * The tracker clock: host monotonic time in ns (CLOCK_MONOTONIC). Live samples are stamped on
 * it; replay and faster-than-real-time simulation stamp their own time (see sh_pose).
 * @thread_safety any thread. @since 0.1
 */
SH_API int64_t SH_CALL sh_get_time_ns(void);

/* ---------------------------------------------------------------------------------------------
 * Per-frame reads
 * ------------------------------------------------------------------------------------------- */

/**
 * Reads one segment's pose, in the tracker's convention: a copy of the hand's last solve (the
 * driver thread solves the hand after every new sample of a channel bound to it, or once per
 * frame for a source that delivers its channels of one instant together), with
 * SH_POSE_STALE and SH_POSE_POSITION_TRACKED judged now, on each input's source clock (the
 * host's coarse monotonic clock: up to one kernel tick late, a few ms). Never blocks, never
 * allocates, never a torn value.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (bad hand/segment, NULL out).
 *         A hand with no data is not an error: out_pose->flags is then 0.
 * @thread_safety any thread, wait-free with respect to driver threads. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_get_segment_pose(const sh_tracker* tracker, sh_hand hand,
                                                     sh_segment segment, sh_pose* out_pose);

/**
 * Reads all 26 segments of a hand from one solve (one call per frame for an engine).
 * @errors as sh_tracker_get_segment_pose. @thread_safety any thread, wait-free. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_get_hand_pose(const sh_tracker* tracker, sh_hand hand,
                                                  sh_hand_pose* out_hand);

/**
 * Reads a hand as correction mode `mode` sees it, from the same samples as the tracker's own
 * mode: the hand solved at this read from each bound IMU channel's filter running in `mode`
 * (through the same mountings, heading alignment and wrist position; STALE judged as for
 * sh_tracker_get_hand_pose; SH_HAND_INDEX_FLEXED is the tracker's own mode's). For the mode
 * the channels run as their own it is the hand sh_tracker_get_hand_pose gives.
 * SH_FILTER_MODE_OFF always works (every IMU channel runs it alongside); the other corrected
 * mode needs SH_TRACKER_COMPARE_MODES at sh_tracker_create. A hand with no data is not an
 * error: out_hand->flags is then 0.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (bad hand or mode, NULL out),
 *         SH_ERROR_INVALID_STATE (a corrected mode other than the tracker's without
 *         SH_TRACKER_COMPARE_MODES: the message says so).
 * @thread_safety any thread; not wait-free (it solves the hand: a few microseconds), never
 *         blocks a driver thread. @since 0.2
 */
SH_API sh_result SH_CALL sh_tracker_get_hand_pose_in_mode(const sh_tracker* tracker, sh_hand hand,
                                                          sh_filter_mode mode,
                                                          sh_hand_pose* out_hand);

/**
 * Reads a segment's ground-truth pose where the sources know it (the simulator): the same
 * skeleton solve on the true sensor orientations and the true wrist position. A read of
 * every segment should use sh_tracker_get_hand_truth: each call here solves the whole hand.
 * @errors as sh_tracker_get_segment_pose; SH_ERROR_NOT_READY if no truth is known for the
 *         segment (out_pose->flags is then 0).
 * @thread_safety any thread; not wait-free (it solves the hand from the channels' truths: a
 *         few microseconds), never blocks a driver thread. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_get_segment_truth(const sh_tracker* tracker, sh_hand hand,
                                                      sh_segment segment, sh_pose* out_pose);

/**
 * Reads all 26 segments' ground-truth poses of a hand from one solve, where the sources know
 * the truth (the simulator): what sh_tracker_get_segment_truth gives for each segment, for the
 * cost of one. timestamp_ns is the newest true input's time; SH_HAND_INDEX_FLEXED is the
 * tracker's (from its own mode's hand). Live sources know no truth.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (bad hand, NULL out),
 *         SH_ERROR_NOT_READY if no segment of the hand has a truth (every segment's flags in
 *         out_hand is then 0).
 * @thread_safety any thread; not wait-free (a solve, as sh_tracker_get_segment_truth), never
 *         blocks a driver thread. @since 0.2
 */
SH_API sh_result SH_CALL sh_tracker_get_hand_truth(const sh_tracker* tracker, sh_hand hand,
                                                   sh_hand_pose* out_hand);

/* ---------------------------------------------------------------------------------------------
 * Channels
 * ------------------------------------------------------------------------------------------- */

#define SH_MAX_SOURCES 32
#define SH_MAX_CHANNELS 64

typedef enum sh_channel_kind {
  SH_CHANNEL_IMU = 0,        /**< a 9-axis IMU: orientation */
  SH_CHANNEL_POSITION = 1,   /**< a position (optical marker): the wrist */
  SH_CHANNEL_RIGID_BODY = 2, /**< position + orientation (optical rigid body) */
  SH_CHANNEL_KIND_MAX_ENUM = 0x7FFFFFFF
} sh_channel_kind;

/** Static description of a channel. */
typedef struct sh_channel_info {
  uint32_t struct_size;
  sh_channel_id id;
  sh_source_id source;
  sh_channel_kind kind;
  sh_hand hand;           /**< bound hand, or SH_HAND_COUNT if unbound */
  sh_segment segment;     /**< bound segment, or SH_SEGMENT_NONE */
  char name[64];          /**< e.g. "imu0", a rigid body's name; NUL-terminated */
  char serial[32];        /**< device serial number (calibration key); "" if none */
} sh_channel_info;

/**
 * Lists channels (two-call idiom): writes min(capacity, count) entries and the total count.
 * The array's stride is out_channels[0].struct_size (0 = this library's size); every other
 * entry's struct_size must be the same or 0.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (NULL count, or NULL array with
 *         capacity > 0), SH_ERROR_STRUCT_SIZE (the stride is below the minimum or not a
 *         multiple of 4, or one of the first min(capacity, count) entries has another non-zero
 *         struct_size; nothing is written),
 *         SH_ERROR_SIZE_INSUFFICIENT (capacity < count; count and the first capacity entries
 *         written).
 * @thread_safety any thread (may briefly lock the registry). @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_enumerate_channels(const sh_tracker* tracker,
                                                       uint32_t capacity, uint32_t* out_count,
                                                       sh_channel_info* out_channels);

/**
 * Binds a channel to a hand segment (replacing the segment's previous channel, which becomes
 * unbound). IMU channels bind to any segment; position channels bind to SH_SEGMENT_WRIST.
 * Pass segment SH_SEGMENT_NONE to unbind (hand is then ignored).
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_NOT_FOUND (channel, e.g. of a removed source),
 *         SH_ERROR_INVALID_ARGUMENT (hand or segment out of range, a position channel on
 *         another segment than the wrist).
 * @thread_safety configuration. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_bind_channel(sh_tracker* tracker, sh_channel_id channel,
                                                 sh_hand hand, sh_segment segment);

typedef enum sh_channel_state_flags {
  SH_CHANNEL_VALID = 1u << 0,      /**< at least one sample was filtered into a valid state */
  SH_CHANNEL_STALE = 1u << 1,      /**< no sample within the stale timeout */
  SH_CHANNEL_HAS_TRUTH = 1u << 2,  /**< the *_truth fields are known (simulator) */
  SH_CHANNEL_STILL = 1u << 3,      /**< the bias estimator considers the sensor still */
  SH_CHANNEL_OCCLUDED = 1u << 4,   /**< optical: the last frame did not see the marker */
  SH_CHANNEL_STATE_FLAGS_MAX_ENUM = 0x7FFFFFFF
} sh_channel_state_flags;

/**
 * Internal state of one channel for displays and tests. Orientations are the sensor frame ->
 * reference frame in the tracker's convention, without mounting offsets.
 */
typedef struct sh_channel_state {
  uint32_t struct_size;
  sh_channel_id id;
  sh_channel_kind kind;
  uint32_t flags;                   /**< sh_channel_state_flags */
  int64_t timestamp_ns;             /**< time of the last sample */
  uint64_t samples;                 /**< samples received */
  sh_quat orientation;              /**< filtered in the tracker's mode */
  sh_quat orientation_uncorrected;  /**< SH_FILTER_MODE_OFF run alongside */
  sh_quat orientation_truth;        /**< ground truth (SH_CHANNEL_HAS_TRUTH) */
  sh_vec3 position_m;               /**< position channels */
  sh_vec3 position_truth_m;         /**< position ground truth (SH_CHANNEL_HAS_TRUTH) */
  sh_vec3 gyro_bias_rad_s;          /**< estimated gyro bias, sensor frame */
  sh_vec3 gyro_bias_truth_rad_s;    /**< injected bias (SH_CHANNEL_HAS_TRUTH) */
  sh_vec3 gyro_rad_s;               /**< last raw sample, sensor frame */
  sh_vec3 accel_m_s2;
  sh_vec3 mag_uT;
  float stillness_alpha;            /**< SLERP weight of the gravity correction, 0..1 */
  float correction_gravity_rad;     /**< angle of the last gravity correction dq_A */
  float correction_mag_rad;         /**< angle of the last magnetic correction dq_M */
  uint32_t reserved[2];             /**< zero; keeps the size a multiple of 8 explicitly */
} sh_channel_state;

/**
 * Reads a channel's state from one consistent snapshot.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT, SH_ERROR_STRUCT_SIZE,
 *         SH_ERROR_NOT_FOUND. @thread_safety any thread, wait-free. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_get_channel_state(const sh_tracker* tracker,
                                                      sh_channel_id channel,
                                                      sh_channel_state* out_state);

/** One latency figure of a channel's samples, in ns. All zero while count is 0. */
typedef struct sh_latency_stats {
  uint64_t count;  /**< samples measured */
  int64_t last_ns; /**< the newest sample's */
  int64_t p50_ns;  /**< median: the upper edge of its histogram bucket (within 12.5 %) */
  int64_t p99_ns;  /**< 99th percentile, the same way */
  int64_t max_ns;  /**< exact */
} sh_latency_stats;

/**
 * How old a channel's data is, and why: each sample's way from the device to a readable pose,
 * split into stages on the host monotonic clock (sh_get_time_ns), since the source started or
 * the last sh_tracker_reset_channel_statistics. For sources with their own clock (replay,
 * simulation with realtime=0) transport_wait and total are not measured (count 0).
 */
typedef struct sh_channel_statistics {
  uint32_t struct_size;
  sh_channel_id id;
  uint64_t samples;            /**< samples published (as sh_channel_state.samples) */
  uint64_t sequence_gaps;      /**< samples missing from the device's own numbering, where
                                    it numbers them (sim, NatNet frames); 0 otherwise */
  int64_t last_sample_ns;      /**< the newest sample's time stamp, on its source's clock */
  int64_t last_published_ns;   /**< when its pose became readable (host clock), 0 if never */
  sh_latency_stats transport_wait; /**< sample time -> the driver's read() returned: the
                                        device, the cable or network and the driver's wait */
  sh_latency_stats decode;     /**< read() returned -> the sample decoded (parse, checks) */
  sh_latency_stats filter;     /**< both orientation filters (the mode's and OFF) */
  sh_latency_stats solve;      /**< the hand skeleton solve (0 for an unbound channel) */
  sh_latency_stats publish;    /**< writing the channel's and the hand's snapshots */
  sh_latency_stats total;      /**< sample time -> its pose readable: the sum, with waits */
} sh_channel_statistics;

/**
 * Reads a channel's latency statistics. Costs about a microsecond (it walks six histograms):
 * call it for displays and diagnostics, not per segment per frame.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (NULL out), SH_ERROR_STRUCT_SIZE,
 *         SH_ERROR_NOT_FOUND (no such channel).
 * @thread_safety any thread; briefly locks the channel registry to find the channel (never
 *        blocks a driver thread). @since 0.2
 */
SH_API sh_result SH_CALL sh_tracker_get_channel_statistics(const sh_tracker* tracker,
                                                           sh_channel_id channel,
                                                           sh_channel_statistics* out_stats);

/**
 * Forgets the latency statistics and the sequence gaps of one channel, or of every channel
 * when channel is SH_INVALID_ID (a benchmark's window, a display's "reset"). A sample being
 * measured meanwhile may or may not count.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_NOT_FOUND.
 * @thread_safety any thread. @since 0.2
 */
SH_API sh_result SH_CALL sh_tracker_reset_channel_statistics(sh_tracker* tracker,
                                                             sh_channel_id channel);

/* ---------------------------------------------------------------------------------------------
 * Source status and events
 * ------------------------------------------------------------------------------------------- */

typedef enum sh_source_state {
  SH_SOURCE_STOPPED = 0,      /**< not started */
  SH_SOURCE_CONNECTING = 1,   /**< opening the device / waiting for the server */
  SH_SOURCE_CONNECTED = 2,    /**< delivering samples */
  SH_SOURCE_DISCONNECTED = 3, /**< lost (unplugged, server gone); retrying with back-off */
  SH_SOURCE_FAILED = 4,       /**< gave up (unsupported device, fatal error); see last_error */
  SH_SOURCE_FINISHED = 5,     /**< a finite source (replay, sim with duration) reached its end */
  SH_SOURCE_STATE_MAX_ENUM = 0x7FFFFFFF
} sh_source_state;

/**
 * @return the lowercase name of a source state ("connected"), or NULL if out of range: the
 *         one spelling the bindings, the demo and the tools show.
 * @pointer_lifetime static. @thread_safety any thread. @since 0.2
 */
SH_API const char* SH_CALL sh_source_state_name(sh_source_state state);

/** Health of a source. Strings are NUL-terminated and truncated to fit. */
typedef struct sh_source_status {
  uint32_t struct_size;
  sh_source_id id;
  sh_source_state state;
  uint32_t channel_count;
  double sample_rate_hz;     /**< measured over the last second, per channel */
  uint64_t packets;          /**< packets / frames / samples received */
  uint64_t errors;           /**< every malformed input counted below, and others */
  uint64_t checksum_errors;
  uint64_t resyncs;
  uint64_t dropped_bytes;
  uint64_t dropped_frames;
  uint64_t malformed_packets;
  uint64_t reconnects;
  int64_t last_sample_ns;
  char uri[256];
  char device[64];           /**< device identity: serial number, server application */
  char firmware[64];         /**< firmware / protocol version */
  char last_error[256];
} sh_source_status;

/**
 * Reads a source's status. @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT,
 * SH_ERROR_STRUCT_SIZE, SH_ERROR_NOT_FOUND.
 * @thread_safety any thread (may briefly lock the source's status). @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_get_source_status(const sh_tracker* tracker,
                                                      sh_source_id source,
                                                      sh_source_status* out_status);

/* ---------------------------------------------------------------------------------------------
 * Serial ports
 * ------------------------------------------------------------------------------------------- */

/** Flags of sh_serial_port_info::flags. */
typedef enum sh_serial_port_flags {
  SH_SERIAL_PORT_USB = 1u << 0,  /**< a USB device: usb_vid and usb_pid are known */
  SH_SERIAL_PORT_YOST = 1u << 1, /**< Yost Labs' USB vendor id (0x2476): a 3-Space sensor */
  /** A Yost 3-Space 3.0 device (product id rule, docs/yost.md): this library cannot drive it. */
  SH_SERIAL_PORT_YOST_V3 = 1u << 2,
  SH_SERIAL_PORT_FLAGS_MAX_ENUM = 0x7FFFFFFF
} sh_serial_port_flags;

/**
 * One serial port of this machine. 464 bytes; growable (struct_size rules, docs/abi.md).
 * Strings are NUL-terminated and truncated to fit.
 */
typedef struct sh_serial_port_info {
  uint32_t struct_size;      /**< set by the caller in element 0 (0 in the others or the same) */
  uint32_t flags;            /**< sh_serial_port_flags */
  uint16_t usb_vid;          /**< USB vendor id (SH_SERIAL_PORT_USB), else 0 */
  uint16_t usb_pid;          /**< USB product id (SH_SERIAL_PORT_USB), else 0 */
  uint32_t reserved;         /**< zero */
  char path[256];            /**< "/dev/ttyACM0", "COM3": the PATH of "yost:PATH?segment=.." */
  char description[128];     /**< the product or driver's name, "" if unknown */
  char serial_number[64];    /**< the USB serial number, "" if unknown */
} sh_serial_port_info;

/**
 * Lists the serial ports present now, in the system's order: on Linux through libserialport
 * (loaded at the first call, docs/packaging.md), USB ids included; on Windows the COM ports
 * of the registry (no USB ids: probe a port to identify it). Pseudo-terminals (the Yost
 * emulator's ports) are never listed; open them by path. The array's stride is
 * out_ports[0].struct_size (0: this library's size), as for sh_tracker_enumerate_channels.
 * @param capacity  entries out_ports has room for (0 and NULL: only count; that call returns
 *        SH_ERROR_SIZE_INSUFFICIENT when there are ports, like every two-call list).
 * @param out_count  receives the number of ports found, even when it exceeds capacity.
 * @errors SH_ERROR_INVALID_ARGUMENT (NULL), SH_ERROR_STRUCT_SIZE, SH_ERROR_SIZE_INSUFFICIENT
 *         (more ports than capacity: the first capacity are written), SH_ERROR_UNSUPPORTED
 *         (Linux: libserialport cannot be loaded; the message says where it looked),
 *         SH_ERROR_IO (the system refused the listing).
 * @thread_safety any thread. @since 0.2
 */
SH_API sh_result SH_CALL sh_enumerate_serial_ports(uint32_t capacity, uint32_t* out_count,
                                                   sh_serial_port_info* out_ports);

typedef enum sh_event_type {
  SH_EVENT_NONE = 0,
  SH_EVENT_FLEX_BEGIN = 1,          /**< hand's index finger flexed past the begin threshold */
  SH_EVENT_FLEX_END = 2,            /**< ... and came back below the end threshold */
  SH_EVENT_SOURCE_CONNECTED = 3,
  SH_EVENT_SOURCE_DISCONNECTED = 4,
  SH_EVENT_SOURCE_FINISHED = 5,
  SH_EVENT_SOURCE_ERROR = 6,        /**< result holds the error; see the source's last_error */
  SH_EVENT_CALIBRATION_DONE = 7,
  SH_EVENT_CHANNEL_ADDED = 8,
  /** The recording stopped on a write error (disk full, I/O error); result holds the code
   *  and sh_tracker_get_recording_status() the message. @since 0.1 */
  SH_EVENT_RECORDING_ERROR = 9,
  SH_EVENT_TYPE_MAX_ENUM = 0x7FFFFFFF
} sh_event_type;

/** One event. A fixed 40-byte record (layout pinned, docs/abi.md) with no struct_size, and it
 *  will not grow: a new kind of event is a new sh_event_type carried in these fields (its
 *  details, if more, read by a query function of its own), so callers of every version copy
 *  the same 40 bytes. */
typedef struct sh_event {
  sh_event_type type;
  sh_hand hand;               /**< flex and calibration events */
  sh_source_id source;        /**< source events */
  sh_channel_id channel;      /**< channel events */
  int64_t timestamp_ns;       /**< tracker clock */
  float value;                /**< flex events: index flexion in rad */
  sh_result result;           /**< error events */
  uint64_t sequence;          /**< event number, from 1; gaps mean events were dropped */
} sh_event;

/**
 * Takes the oldest event from the tracker's queue (capacity 1024; when full the oldest is
 * dropped, visible as a gap in sequence).
 * @return SH_OK with an event, SH_EVENT_UNAVAILABLE (success, out_event->type = NONE) if none.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT.
 * @thread_safety any thread (locks the queue briefly; never waits for a driver's I/O).
 * @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_poll_event(sh_tracker* tracker, sh_event* out_event);

/* ---------------------------------------------------------------------------------------------
 * Skeleton and calibration
 * ------------------------------------------------------------------------------------------- */

/**
 * Flat-hand tare: with the hand held flat (palm down, fingers together and straight) and
 * pointing forward, sets each bound IMU's mounting offset so that its segment reads the rest
 * pose, and (when set_heading is 1) the heading alignment so that forward is -Z of the output
 * frame. Emits SH_EVENT_CALIBRATION_DONE.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT, SH_ERROR_INVALID_STATE (not
 *         running), SH_ERROR_NOT_READY (the palm channel has no valid orientation yet).
 * @thread_safety configuration. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_calibrate_flat_hand(sh_tracker* tracker, sh_hand hand,
                                                        int set_heading);

/**
 * Clears a hand's mounting offsets (identity) and the heading alignment.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT. @thread_safety configuration.
 * @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_reset_calibration(sh_tracker* tracker, sh_hand hand);

/**
 * Sets / gets the mounting offset of a channel: the segment frame -> sensor frame rotation
 * (v_sensor = q (x) v_segment (x) q*). Identity when a sensor's axes are the segment's.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (NULL, non-unit quaternion),
 *         SH_ERROR_NOT_FOUND. @thread_safety configuration (set), any thread (get). @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_set_mounting(sh_tracker* tracker, sh_channel_id channel,
                                                 const sh_quat* segment_to_sensor);
SH_API sh_result SH_CALL sh_tracker_get_mounting(const sh_tracker* tracker,
                                                 sh_channel_id channel, sh_quat* out);

/**
 * Sets / gets the heading alignment: a rotation about the vertical axis applied to every IMU
 * orientation, from the IMU earth frame to the tracking (optical) frame. Radians,
 * counter-clockwise seen from above. @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT.
 * @thread_safety configuration (set), any thread (get). @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_set_heading_alignment(sh_tracker* tracker, float yaw_rad);
SH_API sh_result SH_CALL sh_tracker_get_heading_alignment(const sh_tracker* tracker,
                                                          float* out_yaw_rad);

/**
 * Heading alignment from an optical rigid body: with a rigid-body channel bound to the hand's
 * wrist whose axes are set (in Motive) like the hand's (-Z along the fingers, +Y out of the
 * back of the hand), sets the heading alignment so that the palm's heading equals the rigid
 * body's. Call with the hand still. Emits SH_EVENT_CALIBRATION_DONE.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT, SH_ERROR_INVALID_STATE (not
 *         running), SH_ERROR_NOT_READY (no valid palm orientation, or no tracked rigid body
 *         with an orientation on the hand's wrist).
 * @thread_safety configuration. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_align_heading_to_rigid_body(sh_tracker* tracker, sh_hand hand);

/**
 * Saves the calibration (mounting offsets keyed by sensor serial number, heading alignment) to
 * a JSON file at the caller's path (format: docs/calibration.md). The library never picks a
 * path itself. Channels without a serial number are skipped.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT, SH_ERROR_IO.
 * @thread_safety configuration. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_save_calibration(const sh_tracker* tracker,
                                                     const char* path);

/**
 * Loads a calibration file: applies the mounting offset of every present channel whose serial
 * matches, and the heading alignment; remembers the others for channels that appear later.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT, SH_ERROR_IO (cannot read),
 *         SH_ERROR_FORMAT (not valid calibration JSON; nothing is applied).
 * @thread_safety configuration. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_load_calibration(sh_tracker* tracker, const char* path);

/**
 * Sets the length of the bone that starts at a joint (e.g. SH_SEGMENT_INDEX_PROXIMAL: knuckle
 * to PIP joint), metres, > 0 and < 0.5. Defaults: adult hand, docs/skeleton.md.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT. @thread_safety configuration.
 * @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_set_bone_length(sh_tracker* tracker, sh_hand hand,
                                                    sh_segment segment, float length_m);
SH_API sh_result SH_CALL sh_tracker_get_bone_length(const sh_tracker* tracker, sh_hand hand,
                                                    sh_segment segment, float* out_length_m);

/**
 * Sets where a hand's wrist sits when no position channel is bound or tracking is lost for
 * good (in the tracker's convention). Default: left (-0.15, 1.0, -0.3), right (0.15, 1.0, -0.3)
 * in the right-handed Y-up frame. @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT.
 * @thread_safety configuration. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_set_hand_anchor(sh_tracker* tracker, sh_hand hand,
                                                    const sh_vec3* position_m);

/**
 * Index flexion event thresholds (MCP + PIP flexion), with hysteresis: FLEX_BEGIN when the
 * flexion rises above begin_rad, FLEX_END when it falls below end_rad. Defaults 1.0 and 0.7 rad.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (end_rad >= begin_rad, negative).
 * @thread_safety configuration. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_set_flex_thresholds(sh_tracker* tracker, float begin_rad,
                                                        float end_rad);

/**
 * Staleness: a channel with no sample for stale_s is flagged SH_POSE_STALE (value held); a
 * position channel with none for lost_s no longer counts as tracked (the wrist is held where
 * it was, never moved to the origin). Defaults 0.25 s and 2 s.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT. @thread_safety configuration.
 * @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_set_timeouts(sh_tracker* tracker, double stale_s,
                                                 double lost_s);

/* ---------------------------------------------------------------------------------------------
 * Standalone filter (offline use on any IMU data)
 * ------------------------------------------------------------------------------------------- */

typedef struct sh_filter sh_filter;

/** How the still-period bias estimate averages (the paper leaves it open). */
typedef enum sh_bias_average {
  /** Mean over the whole current still run (at least bias_window_s long). */
  SH_BIAS_AVERAGE_RUN = 0,
  /** Mean of the last bias_window_s only (the paper's literal 5 samples). */
  SH_BIAS_AVERAGE_WINDOW = 1,
  SH_BIAS_AVERAGE_MAX_ENUM = 0x7FFFFFFF
} sh_bias_average;

/** Filter parameters (docs/filter.md explains each). Layout pinned (docs/abi.md). */
typedef struct sh_filter_params {
  uint32_t struct_size;
  sh_filter_mode mode;
  sh_convention earth_frame;        /**< frame sh_filter_get_orientation reports in */
  sh_bias_average bias_average;
  float bias_window_s;              /**< still time before a bias estimate (paper: 0.25) */
  float still_gyro_threshold_rad_s; /**< per-sample rate magnitude below which a sample is still */
  float still_accel_threshold_m_s2; /**< | |a| - g | below which a sample is still */
  float alpha_still;                /**< SLERP weight of q_GA when fully still */
  float alpha_moving;               /**< SLERP weight of q_GA in rapid motion */
  float alpha_gyro_scale_rad_s;     /**< |w_B| at which stillness reaches 0 */
  float alpha_accel_scale_m_s2;     /**< | |a| - g | at which stillness reaches 0 */
  float gravity_m_s2;               /**< g for the stillness test */
  float init_timeout_s;             /**< initialise from the current sample if not still by then */
  float improved_tilt_tau_s;        /**< IMPROVED: tilt correction time constant, s (gain 1/tau
                                         in 1/s; default 1.5) */
  float improved_heading_tau_s;     /**< IMPROVED: heading correction time constant, s
                                         (default 30) */
  float improved_bias_tau_s;        /**< IMPROVED: a still run of T s moves the bias estimate
                                         T / (T + tau) of the way to its mean, s (default 1) */
  /* Appended in 0.1 (issue 9); all IMPROVED only, documented in docs/filter.md. */
  float improved_acc_lowpass_tau_s; /**< low-pass of the accelerometer in the gyro's frame
                                         before the tilt correction (two stages of tau/2), s
                                         (default 1.5) */
  float improved_motion_bias_tau_s; /**< bias estimation in motion from the corrections, s; 0 = off
                                         (default 600) */
  float improved_acc_reject_m_s2;   /**< | |a| - g | above which a shock holds the tilt correction
                                         (never the low-pass), m/s^2 (default 50) */
  float improved_acc_reject_max_s;  /**< a hold lasts at most this long, s (default 1) */
  float improved_mag_norm_tolerance; /**< |m| off the reference by more than this fraction = a
                                         magnetic disturbance (default 0.1) */
  float improved_mag_dip_tolerance_rad; /**< dip angle off the reference by more = a disturbance,
                                         rad (default 0.1) */
  float improved_mag_reject_max_s;  /**< after this long disturbed, a steady new field becomes the
                                         reference, s (default 20) */
  float improved_still_gain_boost;  /**< the tilt gain is multiplied by
                                         1 + boost * stillness (default 1) */
} sh_filter_params;

typedef enum sh_filter_state_flags {
  SH_FILTER_INITIALISED = 1u << 0,
  SH_FILTER_STILL = 1u << 1,
  SH_FILTER_BIAS_VALID = 1u << 2,
  SH_FILTER_STATE_FLAGS_MAX_ENUM = 0x7FFFFFFF
} sh_filter_state_flags;

/** Filter internals after the last update. */
typedef struct sh_filter_state {
  uint32_t struct_size;
  uint32_t flags;                   /**< sh_filter_state_flags */
  uint64_t samples;                 /**< updates so far */
  sh_quat orientation;              /**< q_OUT in params.earth_frame */
  sh_quat orientation_gyro;         /**< q_G of the last update (Eq. 4), in earth_frame */
  sh_quat correction_gravity;       /**< dq_A (Eq. 6), sensor frame */
  sh_quat correction_mag;           /**< dq_M (Eq. 11), sensor frame */
  sh_vec3 gyro_bias_rad_s;          /**< b (Eq. 2) */
  float stillness_alpha;            /**< alpha (Eq. 15) */
  float correction_gravity_rad;     /**< angle of dq_A */
  float correction_mag_rad;         /**< angle of dq_M */
  sh_vec3 gravity_ref_m_s2;         /**< A_int, ENU */
  sh_vec3 mag_ref_uT;               /**< M_int, ENU */
} sh_filter_state;

/**
 * Fills the first struct_size bytes of params with the defaults (documented in
 * docs/filter.md; mode IMPROVED, earth frame ENU). Call it through the sh_filter_params_init
 * macro, which passes sizeof the caller's struct.
 * @errors SH_ERROR_INVALID_ARGUMENT (NULL), SH_ERROR_STRUCT_SIZE (below the minimum; nothing
 *         written). @thread_safety any thread. @since 0.2
 */
SH_API sh_result SH_CALL sh_filter_params_init_sized(sh_filter_params* params,
                                                     uint32_t struct_size);

/**
 * The 0.1 form, for bindings that cannot use the macro: fills the struct's first released
 * layout (96 bytes, whatever the library's size), so it is safe with a struct of any version.
 * @errors SH_ERROR_INVALID_ARGUMENT (NULL). @thread_safety any thread. @since 0.1
 */
SH_API sh_result SH_CALL sh_filter_params_init(sh_filter_params* params);
/** sh_filter_params_init(&params): the defaults, for the struct as the caller was compiled. */
#define sh_filter_params_init(params) \
  sh_filter_params_init_sized((params), (uint32_t)sizeof(*(params)))

/**
 * Creates a filter. @param params NULL = defaults; read during the call only.
 * @param out  receives the handle; set to NULL on failure.
 * @errors SH_ERROR_INVALID_ARGUMENT (NULL out, a parameter out of range: the message names it),
 *         SH_ERROR_STRUCT_SIZE, SH_ERROR_OUT_OF_MEMORY, SH_ERROR_LIMIT (SH_MAX_HANDLES trackers
 *         and filters are live).
 * @thread_safety any thread; one filter object must not be used by two threads at once.
 * @since 0.1
 */
SH_API sh_result SH_CALL sh_filter_create(const sh_filter_params* params, sh_filter** out);

/** Frees a filter; NULL and a handle that is not live (never created, already destroyed) are
 *  no-ops. @since 0.1 */
SH_API void SH_CALL sh_filter_destroy(sh_filter* filter);

/**
 * Feeds one sample. gyro in rad/s, accel as specific force in m/s^2 (reads +g up at rest),
 * mag in uT (NULL if the sensor has none: no magnetic correction), all in one right-handed
 * sensor frame; dt_s is the time since the previous sample (> 0, <= 1).
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (NULL gyro/accel, dt out of range,
 *         non-finite values; the sample is ignored).
 * @thread_safety not concurrently on one filter. @since 0.1
 */
SH_API sh_result SH_CALL sh_filter_update(sh_filter* filter, const float gyro_rad_s[3],
                                          const float accel_m_s2[3], const float mag_uT[3],
                                          double dt_s);

/**
 * Feeds `count` samples in order and reports the orientation after each: exactly what `count`
 * calls of sh_filter_update, each followed by sh_filter_get_orientation, give (bit for bit), in
 * one call — for offline analysis, benchmarks and bindings that hold samples in arrays.
 * @param gyro_rad_s, accel_m_s2  3 * count floats each, sample k at [3k], [3k+1], [3k+2]; the
 *        units and frame of sh_filter_update. May be NULL only when count is 0.
 * @param mag_uT  3 * count floats, or NULL: no magnetometer (no magnetic correction).
 * @param dt_s    count time steps (dt_s[k]: the time from sample k-1 to sample k, s, in (0, 1]),
 *                or NULL: every step is fixed_dt_s (then in (0, 1]).
 * @param out_orientation  count quaternions (sensor -> params.earth_frame), or NULL; the
 *        orientation after sample k at [k], all four components 0 while the filter has not
 *        initialised (where sh_filter_get_orientation says SH_ERROR_NOT_READY).
 * @param out_processed  receives how many samples were applied (count on success), may be NULL.
 * @errors SH_ERROR_INVALID_HANDLE; SH_ERROR_INVALID_ARGUMENT (NULL gyro or accel with count > 0;
 *         a time step out of range or a non-finite value at sample k: samples before k stay
 *         applied, sample k and the rest are not, *out_processed = k and the message names k).
 * @thread_safety not concurrently on one filter. @since 0.2
 */
SH_API sh_result SH_CALL sh_filter_update_batch(sh_filter* filter, uint32_t count,
                                                const float* gyro_rad_s, const float* accel_m_s2,
                                                const float* mag_uT, const double* dt_s,
                                                double fixed_dt_s, sh_quat* out_orientation,
                                                uint32_t* out_processed);

/**
 * The current orientation (sensor -> params.earth_frame).
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT, SH_ERROR_NOT_READY (not yet
 *         initialised; out is identity). @thread_safety not concurrently with update. @since 0.1
 */
SH_API sh_result SH_CALL sh_filter_get_orientation(const sh_filter* filter, sh_quat* out);

/** Reads / replaces the parameters (set keeps the state: switch modes mid-stream).
 *  @errors SH_ERROR_INVALID_HANDLE; SH_ERROR_INVALID_ARGUMENT (NULL; set: a parameter out of
 *  range, the message names it, nothing changes), SH_ERROR_STRUCT_SIZE. @since 0.1 */
SH_API sh_result SH_CALL sh_filter_get_params(const sh_filter* filter, sh_filter_params* out);
SH_API sh_result SH_CALL sh_filter_set_params(sh_filter* filter, const sh_filter_params* params);

/** Reads the internals. @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT,
 *  SH_ERROR_STRUCT_SIZE. @since 0.1 */
SH_API sh_result SH_CALL sh_filter_get_state(const sh_filter* filter, sh_filter_state* out);

/** Forgets the state (orientation, bias, references); parameters stay.
 *  @errors SH_ERROR_INVALID_HANDLE. @since 0.1 */
SH_API sh_result SH_CALL sh_filter_reset(sh_filter* filter);

/* ---------------------------------------------------------------------------------------------
 * Recording (format: docs/recording.md) and filter parameters for replay
 * ------------------------------------------------------------------------------------------- */

typedef enum sh_recording_state {
  SH_RECORDING_IDLE = 0,   /**< no recording (never started, or stopped cleanly) */
  SH_RECORDING_ACTIVE = 1, /**< writing */
  /** Stopped by a write error (see error and last_error). Everything written before the fault
   *  is in the file; call sh_tracker_stop_recording() to close it. */
  SH_RECORDING_FAILED = 2,
  SH_RECORDING_STATE_MAX_ENUM = 0x7FFFFFFF
} sh_recording_state;

/** The current or last recording. 568 bytes; layout pinned (docs/abi.md). */
typedef struct sh_recording_status {
  uint32_t struct_size;
  sh_recording_state state;
  sh_result error;          /**< SH_OK, or the fault that stopped a FAILED recording */
  uint32_t reserved;        /**< zero */
  uint64_t records;         /**< records written to the file (header records included) */
  uint64_t samples;         /**< raw samples accepted (IMU samples + optical frames) */
  uint64_t dropped_samples; /**< samples lost because the writer fell behind (0 in normal use) */
  uint64_t bytes_written;   /**< file size so far */
  int64_t started_ns;       /**< tracker clock (sh_get_time_ns) at the start */
  char path[256];           /**< the file, NUL-terminated (truncated to fit) */
  char last_error[256];     /**< "" unless state is FAILED */
} sh_recording_status;

/**
 * Starts recording every raw sample of every source (as received, with its time stamps), the
 * sources, channels, bindings, calibration, filter parameters and `metadata` to a new file
 * at `path` (created or truncated; the library never picks a path). Sources and channels added
 * later, and calibration and binding changes, are recorded when they happen. Samples are
 * queued and written by a recorder thread: driver threads never wait for the disk. Data reach
 * the OS within 50 ms and the disk (fdatasync) within 1 s; after a crash, a kill or a power
 * loss every complete record in the file is readable. Replay with the "replay:" source.
 * @param path  the file, e.g. "session.shrec".
 * @param metadata_json  NULL, or a JSON object stored verbatim in the file header, e.g.
 *        {"subject":"S01","notes":"static test"}. Read during the call only.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (NULL or empty path, metadata not
 *         a JSON object), SH_ERROR_INVALID_STATE (already recording; stop first), SH_ERROR_IO (the
 *         file cannot be created or written: the message names the path and the OS error).
 *         A write failure later stops the recording: state SH_RECORDING_FAILED, event
 *         SH_EVENT_RECORDING_ERROR with result SH_ERROR_IO; the tracker keeps running.
 * @thread_safety configuration. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_start_recording(sh_tracker* tracker, const char* path,
                                                    const char* metadata_json);

/**
 * Stops the recording: writes an end record, writes everything queued, fsyncs and closes
 * the file. Also closes a FAILED recording. No recording is not an error (SH_OK).
 * sh_tracker_destroy() stops a running recording the same way.
 * @errors SH_ERROR_INVALID_HANDLE. @thread_safety configuration. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_stop_recording(sh_tracker* tracker);

/**
 * The current recording's status (or the last one's after a stop).
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT, SH_ERROR_STRUCT_SIZE.
 * @thread_safety any thread (locks the recorder briefly). @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_get_recording_status(const sh_tracker* tracker,
                                                         sh_recording_status* out_status);

/**
 * Samples of one source accepted by the current (or last) recording.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (NULL), SH_ERROR_NOT_FOUND.
 * @thread_safety any thread. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_get_recorded_samples(const sh_tracker* tracker,
                                                         sh_source_id source,
                                                         uint64_t* out_samples);

/**
 * Sets the filter parameters of every IMU channel's filter (mode included; the uncorrected
 * SH_FILTER_MODE_OFF companion stays OFF): existing channels keep their state (like
 * sh_filter_set_params), channels added later start with them. Replay sources use the
 * recording's own parameters unless opened with "filter=tracker" (docs/uris.md), which makes
 * this the way to re-filter a session with other parameters.
 * Default: sh_filter_params_init() with sh_tracker_desc::filter_mode.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (NULL, a parameter out of range:
 *         the message names it), SH_ERROR_STRUCT_SIZE, SH_ERROR_INVALID_STATE (running: stop
 *         first). @thread_safety configuration. @since 0.1
 */
SH_API sh_result SH_CALL sh_tracker_set_filter_params(sh_tracker* tracker,
                                                      const sh_filter_params* params);
/** Reads the tracker's filter parameters. @errors SH_ERROR_INVALID_HANDLE,
 *  SH_ERROR_INVALID_ARGUMENT, SH_ERROR_STRUCT_SIZE. @thread_safety any thread. @since 0.1 */
SH_API sh_result SH_CALL sh_tracker_get_filter_params(const sh_tracker* tracker,
                                                      sh_filter_params* out_params);

/* ---------------------------------------------------------------------------------------------
 * Reading recordings: a file's channels, raw samples and damage, for analysis (docs/recording.md
 * "Reading a recording"). Poses from a recording: a tracker with "replay:FILE?speed=step".
 * ------------------------------------------------------------------------------------------- */

/** A recording read into memory (sh_recording_open). Its own handle kind (see "Handles"). */
typedef struct sh_recording sh_recording;

/** What a recording holds. 64 bytes; growable (struct_size rules, docs/abi.md). @since 0.2 */
typedef struct sh_recording_info {
  uint32_t struct_size;
  uint32_t format_version;   /**< the file's format version */
  uint32_t channel_count;    /**< channels described (sh_recording_enumerate_channels) */
  uint32_t damage_count;     /**< damaged regions skipped (sh_recording_get_damage) */
  uint64_t records;          /**< intact records */
  uint64_t imu_samples;      /**< IMU samples, every channel */
  uint64_t position_samples; /**< optical frames, every channel */
  uint64_t damaged_bytes;    /**< bytes skipped as damaged */
  uint64_t malformed_samples; /**< intact sample records whose payload does not decode */
  uint32_t complete;         /**< 1: the file ends with its end record (a clean stop) */
  uint32_t reserved;         /**< zero */
} sh_recording_info;

typedef enum sh_recorded_sample_flags {
  SH_RECORDED_HAS_MAG = 1u << 0,         /**< IMU: the magnetometer was read */
  SH_RECORDED_HAS_TRUTH = 1u << 1,       /**< simulator ground truth is filled in */
  SH_RECORDED_TRACKED = 1u << 2,         /**< optical: the marker was seen in this frame */
  SH_RECORDED_HAS_ORIENTATION = 1u << 3, /**< optical: a rigid body's orientation is filled in */
  SH_RECORDED_SAMPLE_FLAGS_MAX_ENUM = 0x7FFFFFFF
} sh_recorded_sample_flags;

/** One raw IMU sample as it was recorded. A fixed 104-byte record (it will not grow: a later
 *  version adds a function of its own). Times on the recording tracker's clock. */
typedef struct sh_recorded_imu_sample {
  int64_t time_ns;           /**< sample time */
  int64_t device_time_ns;    /**< the device's own time stamp (0 if none) */
  int64_t arrival_ns;        /**< host time its bytes were read (0 if unknown) */
  uint64_t device_sequence;  /**< the device's sample number (0 if none) */
  sh_vec3 gyro_rad_s;        /**< sensor frame */
  sh_vec3 accel_m_s2;        /**< specific force (+g up at rest) */
  sh_vec3 mag_uT;            /**< zeros without SH_RECORDED_HAS_MAG */
  uint32_t flags;            /**< sh_recorded_sample_flags */
  sh_quat truth;             /**< sensor -> ENU, with SH_RECORDED_HAS_TRUTH */
  sh_vec3 bias_truth_rad_s;  /**< the simulated gyro bias, with SH_RECORDED_HAS_TRUTH */
  uint32_t reserved;         /**< zero */
} sh_recorded_imu_sample;

/** One optical frame of a position or rigid-body channel as recorded (right-handed, Y up,
 *  metres). A fixed 80-byte record. */
typedef struct sh_recorded_position_sample {
  int64_t time_ns;
  int64_t device_time_ns;
  int64_t arrival_ns;
  uint64_t device_sequence;  /**< the server's frame number (0 if none) */
  sh_vec3 position_m;
  uint32_t flags;            /**< sh_recorded_sample_flags */
  sh_quat orientation;       /**< with SH_RECORDED_HAS_ORIENTATION */
  sh_vec3 position_truth_m;  /**< with SH_RECORDED_HAS_TRUTH */
  uint32_t reserved;         /**< zero */
} sh_recorded_position_sample;

/** A damaged region the reader skipped (bad CRC, bad framing, a record cut off by a crash). A
 *  fixed 24-byte record. */
typedef struct sh_recording_damage {
  uint64_t offset;  /**< byte offset in the file where the damage starts */
  uint64_t length;  /**< bytes skipped */
  uint32_t at_end;  /**< 1: the file ends inside it (an interrupted recording) */
  uint32_t reserved;
} sh_recording_damage;

/**
 * Reads a whole recording into memory: every intact record, by channel in file order. Damage
 * is skipped, as by the replay source, and listed (sh_recording_get_damage); it is not an
 * error. The file is closed when the call returns.
 * @errors SH_ERROR_INVALID_ARGUMENT (NULL), SH_ERROR_IO (cannot be read: the message names the
 *         path and the OS error), SH_ERROR_FORMAT (not a recording, a newer format version, a
 *         malformed channel record: the message names the byte), SH_ERROR_OUT_OF_MEMORY,
 *         SH_ERROR_LIMIT (SH_MAX_HANDLES handles are live).
 * @thread_safety any thread; a recording may then be read by several threads at once (it never
 *         changes). @since 0.2
 */
SH_API sh_result SH_CALL sh_recording_open(const char* path, sh_recording** out_recording);

/** Frees a recording; NULL and a handle that is not live are no-ops. @since 0.2 */
SH_API void SH_CALL sh_recording_close(sh_recording* recording);

/** @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT, SH_ERROR_STRUCT_SIZE.
 *  @thread_safety any thread. @since 0.2 */
SH_API sh_result SH_CALL sh_recording_get_info(const sh_recording* recording,
                                               sh_recording_info* out_info);

/**
 * The session record's JSON (library, settings, filter parameters, the caller's metadata
 * under "metadata"; docs/recording.md), NUL-terminated. Two-call idiom: *out_size receives the
 * bytes needed with the NUL; a smaller capacity writes nothing and returns
 * SH_ERROR_SIZE_INSUFFICIENT. "" when the file has no session record.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (NULL out_size, NULL buffer with
 *         capacity > 0), SH_ERROR_SIZE_INSUFFICIENT. @thread_safety any thread. @since 0.2
 */
SH_API sh_result SH_CALL sh_recording_get_metadata(const sh_recording* recording, char* buffer,
                                                   uint32_t capacity, uint32_t* out_size);

/**
 * Lists the recorded channels in the order they first appear, with their recorded id, source,
 * kind, binding, name and serial; the two-call idiom and stride rules of
 * sh_tracker_enumerate_channels.
 * @errors as sh_tracker_enumerate_channels. @thread_safety any thread. @since 0.2
 */
SH_API sh_result SH_CALL sh_recording_enumerate_channels(const sh_recording* recording,
                                                         uint32_t capacity, uint32_t* out_count,
                                                         sh_channel_info* out_channels);

/**
 * Copies a channel's samples [first, first + capacity) in file order; *out_count receives how
 * many were copied (0 past the end). *out_total, if not NULL, receives the channel's count.
 * Use the function of the channel's kind (IMU, or position and rigid body).
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (NULL out_count, NULL array with
 *         capacity > 0), SH_ERROR_NOT_FOUND (no such channel, or one of the other kind).
 * @thread_safety any thread. @since 0.2
 */
SH_API sh_result SH_CALL sh_recording_get_imu_samples(const sh_recording* recording,
                                                      sh_channel_id channel, uint64_t first,
                                                      uint32_t capacity, uint32_t* out_count,
                                                      uint64_t* out_total,
                                                      sh_recorded_imu_sample* out_samples);
SH_API sh_result SH_CALL sh_recording_get_position_samples(
    const sh_recording* recording, sh_channel_id channel, uint64_t first, uint32_t capacity,
    uint32_t* out_count, uint64_t* out_total, sh_recorded_position_sample* out_samples);

/**
 * Damaged region `index` (0 .. damage_count - 1), in file order.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT, SH_ERROR_NOT_FOUND (index past
 *         the last). @thread_safety any thread. @since 0.2
 */
SH_API sh_result SH_CALL sh_recording_get_damage(const sh_recording* recording, uint32_t index,
                                                 sh_recording_damage* out_damage);

/* ---------------------------------------------------------------------------------------------
 * Pose outputs: the hands streamed to other programs over the network (docs/vmc.md)
 * ------------------------------------------------------------------------------------------- */

typedef uint32_t sh_output_id;
/** Pose outputs of one tracker at once. */
#define SH_MAX_OUTPUTS 16

/** A pose output's health. Strings are NUL-terminated and truncated to fit. 600 bytes;
 *  growable (struct_size rules, docs/abi.md). @since 0.2 */
typedef struct sh_output_status {
  uint32_t struct_size;
  sh_output_id id;
  sh_result last_result;     /**< SH_OK, or the code of the last send failure */
  uint32_t reserved;         /**< zero */
  double rate_hz;            /**< the configured rate */
  uint64_t ticks;            /**< ticks run (each reads both hands once and sends them) */
  uint64_t missed_ticks;     /**< ticks skipped because the thread woke a period late */
  uint64_t messages;         /**< OSC messages sent */
  uint64_t datagrams;        /**< UDP datagrams sent (one OSC bundle each) */
  uint64_t bytes;            /**< UDP payload bytes sent */
  uint64_t send_errors;      /**< datagrams the OS refused (buffer full, no route) */
  int64_t started_ns;        /**< tracker clock (sh_get_time_ns) when the output started */
  int64_t last_send_ns;      /**< tracker clock of the last datagram sent, 0 before */
  char uri[256];             /**< the output's URI */
  char last_error[256];      /**< the last send failure, "" if none */
} sh_output_status;

/**
 * Starts streaming both hands to another program: its own thread reads the hands (the same
 * snapshots as sh_tracker_get_hand_pose) at a fixed rate and sends them as UDP datagrams.
 * It never blocks the driver threads or the readers. It runs until removed or until the
 * tracker is destroyed, whether or not the tracker is started (hands with no channel bound
 * are not sent).
 * @param uri  "vmc://HOST[:PORT][?rate_hz=R&hands=both|left|right&trackers=0|1]": the VMC
 *             protocol (OSC; port 39539 by default): the 16 humanoid bones of each hand,
 *             local rotations in Unity's frame against a T-pose, the wrists as trackers,
 *             /VMC/Ext/OK and /VMC/Ext/T. "osc://HOST:PORT[?rate_hz=R&hands=...&prefix=/P]":
 *             our own OSC address space, one message per segment in the tracker's convention.
 *             rate_hz 1 - 1000, default 60. Grammar: docs/uris.md; mapping: docs/vmc.md.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (NULL), SH_ERROR_URI (malformed,
 *         unknown key, bad value: the message names it), SH_ERROR_UNKNOWN_SCHEME (not vmc or
 *         osc), SH_ERROR_DEVICE (the host cannot be resolved, no socket), SH_ERROR_LIMIT
 *         (SH_MAX_OUTPUTS outputs already). Send failures later are counted in the status.
 * @thread_safety configuration. @since 0.2
 */
SH_API sh_result SH_CALL sh_tracker_add_output(sh_tracker* tracker, const char* uri,
                                               sh_output_id* out_output);

/**
 * Stops an output (within one tick: joins its thread). sh_tracker_destroy() stops them all.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_NOT_FOUND. @thread_safety configuration.
 * @since 0.2
 */
SH_API sh_result SH_CALL sh_tracker_remove_output(sh_tracker* tracker, sh_output_id output);

/**
 * Reads an output's status. @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT,
 * SH_ERROR_STRUCT_SIZE, SH_ERROR_NOT_FOUND.
 * @thread_safety any thread (locks the tracker's output list briefly). @since 0.2
 */
SH_API sh_result SH_CALL sh_tracker_get_output_status(const sh_tracker* tracker,
                                                      sh_output_id output,
                                                      sh_output_status* out_status);

/* ---------------------------------------------------------------------------------------------
 * Experiments: the paper's cube task (docs/cube-task.md)
 *
 * The state machine of the cube task (the targets, the touch test, flex acquisition, the
 * per-cube times and Table 1), once for every front end: a front end creates a task, feeds it
 * every frame the task hand's pose and then every event it polled, and renders what
 * sh_cube_task_get_state says (the shown cube's centre, edge and role, the prompt). All
 * positions are in the convention of the poses fed (the tracker's, sh_cube_task_desc::
 * convention); the task converts, the front end does no math. A task needs no tracker: it
 * reads only what it is fed, so it also runs on recorded or synthetic poses.
 *
 * Thread safety: every sh_cube_task_* call locks the task briefly and may come from any
 * thread; feed one task from one thread in order (the pose, then that frame's events).
 * ------------------------------------------------------------------------------------------- */

typedef struct sh_cube_task sh_cube_task;
/** Red cubes a trial: front, left, right, up, down (sh_cube_name). */
#define SH_CUBE_RED_COUNT 5
/** Most trials a task may be given. */
#define SH_CUBE_MAX_TRIALS 1000

typedef enum sh_cube_phase {
  SH_CUBE_PHASE_WAITING_FOR_HAND = 0, /**< no valid touch-point pose yet; no cube shown */
  SH_CUBE_PHASE_BLUE = 1,             /**< the blue start cube (at the origin) is shown */
  SH_CUBE_PHASE_RED = 2,              /**< red cube red_cube is shown */
  SH_CUBE_PHASE_DONE = 3,             /**< every trial completed; no cube shown */
  SH_CUBE_PHASE_MAX_ENUM = 0x7FFFFFFF
} sh_cube_phase;

/** What the shown cube is, for its colour. */
typedef enum sh_cube_role {
  SH_CUBE_ROLE_NONE = 0,   /**< no cube is shown */
  SH_CUBE_ROLE_START = 1,  /**< the blue start cube */
  SH_CUBE_ROLE_TARGET = 2, /**< a red cube */
  SH_CUBE_ROLE_MAX_ENUM = 0x7FFFFFFF
} sh_cube_role;

typedef enum sh_cube_task_flags {
  SH_CUBE_TOUCHING = 1u << 0, /**< the touch point is inside the shown cube (newest pose) */
  SH_CUBE_FLEXED = 1u << 1,   /**< SH_HAND_INDEX_FLEXED in the newest pose: draw the hand green */
  SH_CUBE_TASK_FLAGS_MAX_ENUM = 0x7FFFFFFF
} sh_cube_task_flags;

/** Cube task descriptor. 88 bytes; growable (struct_size rules, docs/abi.md). @since 0.2 */
typedef struct sh_cube_task_desc {
  uint32_t struct_size;
  uint32_t trials;          /**< trials before SH_CUBE_PHASE_DONE, 1 - SH_CUBE_MAX_TRIALS; 3 */
  sh_hand hand;             /**< the task's hand; SH_HAND_RIGHT */
  sh_convention convention; /**< of the poses fed and the positions out (the tracker's);
                                 SH_CONVENTION_RIGHT_HANDED_Y_UP */
  float cube_edge_m;        /**< edge of every cube, (0, 1]; 0.10 */
  float cube_distance_m;    /**< red cube centres from the origin, cube_edge_m - 2; 0.25 */
  char subject_id[64];      /**< the results CSV's subject_id (NUL-terminated); "subject" */
} sh_cube_task_desc;

/**
 * Fills the descriptor with the defaults above for a struct of struct_size bytes. Call it
 * through the sh_cube_task_desc_init macro (sizeof the caller's struct).
 * @errors SH_ERROR_INVALID_ARGUMENT (NULL), SH_ERROR_STRUCT_SIZE.
 * @thread_safety any thread. @since 0.2
 */
SH_API sh_result SH_CALL sh_cube_task_desc_init_sized(sh_cube_task_desc* desc,
                                                      uint32_t struct_size);
#define sh_cube_task_desc_init(desc) \
  sh_cube_task_desc_init_sized((desc), (uint32_t)sizeof(*(desc)))

/** A cube task's state, what a front end renders. Strings are NUL-terminated. 272 bytes;
 *  growable. @since 0.2 */
typedef struct sh_cube_task_state {
  uint32_t struct_size;
  sh_cube_phase phase;
  int32_t red_cube;        /**< 0 - 4 in SH_CUBE_PHASE_RED, else -1 */
  uint32_t trial;          /**< the trial in progress, from 1 (the last one when DONE) */
  uint32_t trials;         /**< the descriptor's */
  uint32_t trials_done;    /**< completed trials (sh_cube_task_get_trial 0 .. trials_done-1) */
  uint32_t acquisitions;   /**< blue and red cubes acquired so far */
  uint32_t flex_events;    /**< SH_EVENT_FLEX_BEGIN events of the task's hand handled */
  uint32_t flags;          /**< sh_cube_task_flags */
  sh_cube_role cube_role;  /**< the shown cube: its colour; NONE: draw no cube */
  sh_vec3 cube_centre_m;   /**< the shown cube's centre (the origin when none is shown) */
  float cube_edge_m;       /**< its edge (the descriptor's) */
  sh_vec3 origin_m;        /**< the touch point of the first valid pose (0 before) */
  sh_vec3 touch_point_m;   /**< the touch point (index knuckle) of the newest valid pose */
  uint32_t times_count;    /**< red cubes acquired in the trial in progress */
  uint32_t reserved;       /**< zero */
  double times_s[SH_CUBE_RED_COUNT]; /**< their times, s (the first times_count) */
  double last_time_s;      /**< the time of the red cube acquired last, s (0 before) */
  int64_t last_acquired_ns; /**< tracker clock of the last acquisition (0 before) */
  char prompt[128];        /**< what to tell the participant, e.g. "Trial 1/3: red cube 2 of 5 (left)" */
} sh_cube_task_state;

/** One completed trial. 72 bytes; growable. @since 0.2 */
typedef struct sh_cube_trial {
  uint32_t struct_size;
  uint32_t trial;                   /**< from 1 */
  double time_s[SH_CUBE_RED_COUNT]; /**< each red cube's time from the previous acquisition */
  double total_s;                   /**< their sum (the paper's total time) */
  int64_t started_ns;               /**< tracker clock of the blue cube's acquisition */
  int64_t finished_ns;              /**< tracker clock of the fifth red cube's */
} sh_cube_trial;

/** One column of Table 1. 40 bytes; a fixed part of sh_cube_summary. @since 0.2 */
typedef struct sh_cube_stat {
  uint32_t n;        /**< trials */
  uint32_t reserved; /**< zero */
  double mean_s;
  double sd_s;       /**< the sample SD (n - 1); 0 when n < 2 */
  double min_s;
  double max_s;      /**< all four 0 when n = 0 */
} sh_cube_stat;

/** The paper's Table 1 over a task's completed trials. 248 bytes; growable. @since 0.2 */
typedef struct sh_cube_summary {
  uint32_t struct_size;
  uint32_t trials;                       /**< completed trials */
  sh_cube_stat cube[SH_CUBE_RED_COUNT];  /**< per red cube (front, left, right, up, down) */
  sh_cube_stat total;                    /**< of the totals */
} sh_cube_summary;

/**
 * Creates a cube task in SH_CUBE_PHASE_WAITING_FOR_HAND. desc NULL: the defaults.
 * @errors SH_ERROR_INVALID_ARGUMENT (out_task NULL; a field out of range: the message names
 *         it), SH_ERROR_STRUCT_SIZE, SH_ERROR_LIMIT (SH_MAX_HANDLES handles live).
 * @thread_safety any thread. @since 0.2
 */
SH_API sh_result SH_CALL sh_cube_task_create(const sh_cube_task_desc* desc,
                                             sh_cube_task** out_task);
/** Destroys a task; NULL or a handle that is not a live task does nothing. Must be the last
 *  call on the task. @since 0.2 */
SH_API void SH_CALL sh_cube_task_destroy(sh_cube_task* task);

/**
 * Feeds the task hand's pose (sh_tracker_get_hand_pose), every frame before that frame's
 * events. The first pose whose SH_SEGMENT_INDEX_PROXIMAL (the touch point) has a valid
 * position and orientation sets the origin and shows the blue cube.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (NULL).
 * @thread_safety any thread (locks the task). @since 0.2
 */
SH_API sh_result SH_CALL sh_cube_task_update(sh_cube_task* task, const sh_hand_pose* pose);

/**
 * Feeds one polled event (any type: only SH_EVENT_FLEX_BEGIN of the task's hand acts). A flex
 * acquires the shown cube if the touch point is inside it in the newest pose fed, or in the
 * newest pose fed stamped at or before the event; times are the events' timestamps.
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (NULL).
 * @thread_safety any thread (locks the task). @since 0.2
 */
SH_API sh_result SH_CALL sh_cube_task_handle_event(sh_cube_task* task, const sh_event* event);

/** Reads the state. @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT,
 *  SH_ERROR_STRUCT_SIZE. @thread_safety any thread. @since 0.2 */
SH_API sh_result SH_CALL sh_cube_task_get_state(const sh_cube_task* task,
                                                sh_cube_task_state* out_state);

/** Reads completed trial `index` (0 .. trials_done - 1). @errors SH_ERROR_INVALID_HANDLE,
 *  SH_ERROR_INVALID_ARGUMENT, SH_ERROR_STRUCT_SIZE, SH_ERROR_NOT_FOUND (no such trial yet).
 *  @thread_safety any thread. @since 0.2 */
SH_API sh_result SH_CALL sh_cube_task_get_trial(const sh_cube_task* task, uint32_t index,
                                                sh_cube_trial* out_trial);

/** Table 1 over the completed trials (what `steadyhand cube-stats` computes from the results
 *  CSV). @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT, SH_ERROR_STRUCT_SIZE.
 *  @thread_safety any thread. @since 0.2 */
SH_API sh_result SH_CALL sh_cube_task_get_summary(const sh_cube_task* task,
                                                  sh_cube_summary* out_summary);

/**
 * Writes the completed trials as the results CSV and Table 1 as CSV (docs/cube-task.md;
 * UTF-8 paths, either may be NULL; files are replaced).
 * @errors SH_ERROR_INVALID_HANDLE, SH_ERROR_INVALID_ARGUMENT (both NULL), SH_ERROR_IO (the
 *         message names the file). @thread_safety any thread. @since 0.2
 */
SH_API sh_result SH_CALL sh_cube_task_write_csv(const sh_cube_task* task,
                                                const char* results_csv_path,
                                                const char* table1_csv_path);

/** "front", "left", "right", "up", "down" for red cube 0 - 4; NULL otherwise.
 *  @thread_safety any thread. @since 0.2 */
SH_API const char* SH_CALL sh_cube_name(int32_t red_cube);

/* ---------------------------------------------------------------------------------------------
 * ABI self-description (for bindings' layout checks)
 * ------------------------------------------------------------------------------------------- */

typedef enum sh_struct_type {
  SH_STRUCT_POSE = 0,
  SH_STRUCT_HAND_POSE = 1,
  SH_STRUCT_TRACKER_DESC = 2,
  SH_STRUCT_CHANNEL_INFO = 3,
  SH_STRUCT_CHANNEL_STATE = 4,
  SH_STRUCT_SOURCE_STATUS = 5,
  SH_STRUCT_EVENT = 6,
  SH_STRUCT_FILTER_PARAMS = 7,
  SH_STRUCT_FILTER_STATE = 8,
  SH_STRUCT_RECORDING_STATUS = 9,
  SH_STRUCT_CHANNEL_STATISTICS = 10,
  SH_STRUCT_OUTPUT_STATUS = 11,
  SH_STRUCT_RECORDING_INFO = 12,
  SH_STRUCT_RECORDED_IMU_SAMPLE = 13,
  SH_STRUCT_RECORDED_POSITION_SAMPLE = 14,
  SH_STRUCT_RECORDING_DAMAGE = 15,
  SH_STRUCT_CUBE_TASK_DESC = 16,
  SH_STRUCT_CUBE_TASK_STATE = 17,
  SH_STRUCT_CUBE_TRIAL = 18,
  SH_STRUCT_CUBE_SUMMARY = 19,
  SH_STRUCT_SERIAL_PORT_INFO = 20,
  SH_STRUCT_TYPE_COUNT = 21,
  SH_STRUCT_TYPE_MAX_ENUM = 0x7FFFFFFF
} sh_struct_type;

/** @return sizeof the struct as the library was compiled, 0 for an unknown type.
 *  @thread_safety any thread. @since 0.1 */
SH_API uint32_t SH_CALL sh_get_struct_size(sh_struct_type type);

#ifdef __cplusplus
}
#endif

/* clang-format on */
#endif /* STEADYHAND_H */
