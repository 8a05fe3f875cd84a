// C shims: the cube task (docs/cube-task.md), a handle of its own over tasks::CubeTask.
#include <fstream>
#include <memory>
#include <mutex>

#include "api/api_common.hpp"
#include "tasks/cube_task.hpp"

using steadyhand::Error;
using steadyhand::tasks::CubeTask;
using namespace steadyhand::api;

/// The handle: the state machine and the lock that serialises every call on it.
struct sh_cube_task {
  static constexpr uint64_t kMagic = 0x5348435542454B54ull;  // "SHCUBEKT"
  uint64_t magic = kMagic;
  mutable std::mutex mutex;
  CubeTask impl;
  explicit sh_cube_task(const sh_cube_task_desc& d) : impl(d) {}
};
static_assert(alignof(sh_cube_task) >= 8, "handles must be 8-aligned");

namespace {

/// Throws Error(SH_ERROR_INVALID_HANDLE) unless t is a live cube task (registry, then magic).
sh_cube_task& task_of(const sh_cube_task* t) {
  if (!t) throw Error(SH_ERROR_INVALID_HANDLE, "task is NULL");
  if (!HandleRegistry::contains(t, HandleKind::kCubeTask)) {
    throw Error(SH_ERROR_INVALID_HANDLE,
                "not a live cube task handle (destroyed, or not made by sh_cube_task_create)");
  }
  if (t->magic != sh_cube_task::kMagic) {
    throw Error(SH_ERROR_INVALID_HANDLE,
                "corrupt cube task handle (its magic word is overwritten)");
  }
  return const_cast<sh_cube_task&>(*t);
}

void write_file(const char* path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw Error(SH_ERROR_IO, std::string("cannot write '") + path + "'");
  f << text;
  f.flush();
  if (!f) throw Error(SH_ERROR_IO, std::string("error writing '") + path + "'");
}

}  // namespace

extern "C" {

SH_API sh_result SH_CALL sh_cube_task_desc_init_sized(sh_cube_task_desc* desc,
                                                      uint32_t struct_size) {
  return guard([&] {
    init_versioned(desc, struct_size, steadyhand::tasks::default_desc(), "desc");
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_cube_task_create(const sh_cube_task_desc* desc,
                                             sh_cube_task** out_task) {
  if (out_task) *out_task = nullptr;
  return guard([&] {
    require(out_task, "out_task");
    const sh_cube_task_desc defaults = steadyhand::tasks::default_desc();
    sh_cube_task_desc d = desc ? read_versioned(desc, "desc", defaults) : defaults;
    steadyhand::tasks::validate(d);
    auto t = std::make_unique<sh_cube_task>(d);
    if (!HandleRegistry::insert(t.get(), HandleKind::kCubeTask)) {
      throw Error(SH_ERROR_LIMIT, "too many live trackers, filters and cube tasks (at most " +
                                      std::to_string(SH_MAX_HANDLES) + ")");
    }
    *out_task = t.release();
    return SH_OK;
  });
}

SH_API void SH_CALL sh_cube_task_destroy(sh_cube_task* task) {
  // As sh_tracker_destroy: a handle that is not live is left alone without being read.
  if (!task || !HandleRegistry::remove(task, HandleKind::kCubeTask)) return;
  if (task->magic != sh_cube_task::kMagic) return;  // corrupt: leak rather than crash
  task->magic = 0;
  delete task;
}

SH_API sh_result SH_CALL sh_cube_task_update(sh_cube_task* task, const sh_hand_pose* pose) {
  return guard([&] {
    sh_cube_task& t = task_of(task);
    require(pose, "pose");
    std::lock_guard<std::mutex> lock(t.mutex);
    t.impl.on_pose(*pose);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_cube_task_handle_event(sh_cube_task* task, const sh_event* event) {
  return guard([&] {
    sh_cube_task& t = task_of(task);
    require(event, "event");
    std::lock_guard<std::mutex> lock(t.mutex);
    t.impl.on_event(*event);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_cube_task_get_state(const sh_cube_task* task,
                                                sh_cube_task_state* out_state) {
  return guard([&] {
    sh_cube_task& t = task_of(task);
    require(out_state, "out_state");
    check_struct_size(*out_state, "out_state");
    sh_cube_task_state s;
    {
      std::lock_guard<std::mutex> lock(t.mutex);
      s = t.impl.state();
    }
    write_versioned(out_state, s, "out_state");
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_cube_task_get_trial(const sh_cube_task* task, uint32_t index,
                                                sh_cube_trial* out_trial) {
  return guard([&] {
    sh_cube_task& t = task_of(task);
    require(out_trial, "out_trial");
    check_struct_size(*out_trial, "out_trial");
    sh_cube_trial r{};
    r.struct_size = sizeof r;
    {
      std::lock_guard<std::mutex> lock(t.mutex);
      const auto& results = t.impl.results();
      if (index >= results.size()) {
        throw Error(SH_ERROR_NOT_FOUND, "no completed trial " + std::to_string(index) + " (" +
                                            std::to_string(results.size()) +
                                            " completed; indices from 0)");
      }
      const auto& tr = results[index];
      r.trial = static_cast<uint32_t>(tr.trial);
      for (size_t i = 0; i < static_cast<size_t>(SH_CUBE_RED_COUNT); ++i)
        r.time_s[i] = tr.time_s[i];
      r.total_s = tr.total_s;
      r.started_ns = tr.started_ns;
      r.finished_ns = tr.finished_ns;
    }
    write_versioned(out_trial, r, "out_trial");
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_cube_task_get_summary(const sh_cube_task* task,
                                                  sh_cube_summary* out_summary) {
  return guard([&] {
    sh_cube_task& t = task_of(task);
    require(out_summary, "out_summary");
    check_struct_size(*out_summary, "out_summary");
    sh_cube_summary s;
    {
      std::lock_guard<std::mutex> lock(t.mutex);
      s = t.impl.summary();
    }
    write_versioned(out_summary, s, "out_summary");
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_cube_task_write_csv(const sh_cube_task* task,
                                                const char* results_csv_path,
                                                const char* table1_csv_path) {
  return guard([&] {
    sh_cube_task& t = task_of(task);
    if (!results_csv_path && !table1_csv_path) {
      throw Error(SH_ERROR_INVALID_ARGUMENT, "results_csv_path and table1_csv_path are both NULL");
    }
    std::string results, table;
    {
      std::lock_guard<std::mutex> lock(t.mutex);
      results = steadyhand::tasks::results_csv(t.impl.desc().subject_id, t.impl.results());
      table = steadyhand::tasks::table1_csv(t.impl.summary());
    }
    if (results_csv_path) write_file(results_csv_path, results);
    if (table1_csv_path) write_file(table1_csv_path, table);
    return SH_OK;
  });
}

SH_API const char* SH_CALL sh_cube_name(int32_t red_cube) {
  return steadyhand::tasks::cube_name(red_cube);
}

}  // extern "C"
