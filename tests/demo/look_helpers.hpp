// Helpers of the demo's "as a person would look" tests: the demo's layout file (NAME.json
// beside a screenshot, or --layout-out), PNG images and masks, child processes with a deadline.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <stb_image.h>
#include <nlohmann/json.hpp>

extern char** environ;

namespace steadyhand::testing::look {

struct Rect {
  int x = 0, y = 0, w = 0, h = 0;
  bool contains(int px, int py) const { return px >= x && py >= y && px < x + w && py < y + h; }
  bool intersects(const Rect& o) const {
    return x < o.x + o.w && o.x < x + w && y < o.y + o.h && o.y < y + h;
  }
  bool inside(int width, int height) const {
    return x >= 0 && y >= 0 && x + w <= width && y + h <= height && w > 0 && h > 0;
  }
  std::string str() const {
    return "(" + std::to_string(x) + "," + std::to_string(y) + " " + std::to_string(w) + "x" +
           std::to_string(h) + ")";
  }
};

inline Rect rect_of(const nlohmann::json& j) {
  return {j.at("x").get<int>(), j.at("y").get<int>(), j.at("w").get<int>(), j.at("h").get<int>()};
}

/// The layout file, or a null json if it cannot be read or parsed (yet).
inline nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) return nullptr;
  std::stringstream ss;
  ss << f.rdbuf();
  return nlohmann::json::parse(ss.str(), nullptr, /*allow_exceptions=*/false);
}

struct Image {
  int w = 0, h = 0;
  std::vector<unsigned char> px;  // RGB, top row first
  explicit Image(const std::string& path) {
    int n = 0;
    unsigned char* p = stbi_load(path.c_str(), &w, &h, &n, 3);
    if (p) px.assign(p, p + static_cast<size_t>(w) * static_cast<size_t>(h) * 3);
    stbi_image_free(p);
    if (!p) w = h = 0;
  }
  bool ok() const { return !px.empty(); }
  const unsigned char* at(int x, int y) const {
    return px.data() + 3 * (static_cast<size_t>(y) * static_cast<size_t>(w) + x);
  }
  bool white(int x, int y) const { return at(x, y)[0] > 127; }  // masks: white = covered
};

/// A child process (argv, no shell) with stdout and stderr to `log`; killed (SIGTERM, then
/// SIGKILL) when destroyed unless it has exited.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::string& log,
        const std::vector<std::string>& env_extra = {}, int extra_fd = -1, int extra_fd_as = -1) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    if (extra_fd >= 0) posix_spawn_file_actions_adddup2(&fa, extra_fd, extra_fd_as);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    std::vector<std::string> env_store;
    for (char** e = environ; *e; ++e) {
      std::string kv = *e;
      bool replaced = false;
      for (const auto& x : env_extra)
        replaced = replaced || kv.substr(0, kv.find('=') + 1) == x.substr(0, x.find('=') + 1);
      if (!replaced) env_store.push_back(kv);
    }
    for (const auto& x : env_extra) env_store.push_back(x);
    std::vector<char*> envp;
    for (auto& e : env_store) envp.push_back(e.data());
    envp.push_back(nullptr);
    if (posix_spawnp(&pid_, args[0], &fa, nullptr, args.data(), envp.data()) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  bool started() const { return pid_ > 0; }
  bool running() {
    if (pid_ <= 0) return false;
    int st = 0;
    if (waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      return false;
    }
    return true;
  }
  void stop() {
    if (!running()) return;
    kill(pid_, SIGTERM);
    for (int i = 0; i < 50; ++i) {  // 2.5 s to exit cleanly
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (!running()) return;
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

/// With STEADYHAND_LOOK_KEEP=DIR set, copies `from` (a test's output) to DIR/`name` when it
/// goes out of scope, so that a person can look at what the test looked at.
class KeepForLooking {
 public:
  KeepForLooking(std::string from, std::string name)
      : from_(std::move(from)), name_(std::move(name)) {}
  ~KeepForLooking() {
    const char* to = std::getenv("STEADYHAND_LOOK_KEEP");
    if (!to || !*to) return;
    std::error_code ec;
    std::filesystem::create_directories(std::string(to) + "/" + name_, ec);
    std::filesystem::copy(from_, std::string(to) + "/" + name_,
                          std::filesystem::copy_options::recursive |
                              std::filesystem::copy_options::overwrite_existing,
                          ec);
  }

 private:
  std::string from_, name_;
};

/// Polls `ready` every 50 ms until it returns true or `timeout_s` pass.
template <typename F>
bool wait_for(double timeout_s, F ready) {
  auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return ready();
}

}  // namespace steadyhand::testing::look
