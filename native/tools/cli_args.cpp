#include "cli_args.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>

namespace steadyhand::cli {

bool Args::has(const std::string& name) const {
  for (const auto& [k, v] : options) {
    if (k == name) return true;
  }
  return false;
}

std::string Args::get(const std::string& name, const std::string& fallback) const {
  for (const auto& [k, v] : options) {
    if (k == name) return v;
  }
  return fallback;
}

double Args::get_double(const std::string& name, double fallback) {
  if (!has(name)) return fallback;
  std::string v = get(name, "");
  char* end = nullptr;
  double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0') {
    ok = false;
    error = "--" + name + " needs a number, got '" + v + "'";
    return fallback;
  }
  return d;
}

Args parse_args(int argc, char** argv, const std::vector<std::string>& valued,
                const std::vector<std::string>& flags) {
  Args a;
  for (int i = 0; i < argc; ++i) {
    std::string s = argv[i];
    if (s.rfind("--", 0) == 0 && s.size() > 2) {
      std::string name = s.substr(2);
      std::string value;
      size_t eq = name.find('=');
      bool inline_value = eq != std::string::npos;
      if (inline_value) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      bool is_valued = false, is_flag = false;
      for (const auto& v : valued) is_valued = is_valued || v == name;
      for (const auto& f : flags) is_flag = is_flag || f == name;
      if (is_flag && !inline_value) {
        a.options.emplace_back(name, "1");
      } else if (is_valued) {
        if (!inline_value) {
          if (i + 1 >= argc) {
            a.ok = false;
            a.error = "--" + name + " needs a value";
            return a;
          }
          value = argv[++i];
        }
        a.options.emplace_back(name, value);
      } else {
        a.ok = false;
        a.error = "unknown option --" + name;
        return a;
      }
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

std::string pose_flags_string(uint32_t f) {
  std::string s;
  s += (f & SH_POSE_ORIENTATION_VALID) ? 'O' : '-';
  s += (f & SH_POSE_POSITION_VALID) ? 'P' : '-';
  s += (f & SH_POSE_ORIENTATION_TRACKED) ? 'T' : '-';
  s += (f & SH_POSE_POSITION_TRACKED) ? 't' : '-';
  s += (f & SH_POSE_INFERRED) ? 'I' : '-';
  s += (f & SH_POSE_STALE) ? 'S' : '-';
  return s;
}

int report(sh_result r, const char* what) {
  std::fprintf(stderr, "steadyhand: %s failed: %s: %s\n", what, sh_result_string(r),
               sh_get_last_error_message());
  return 1;
}

bool parse_filter_mode(const std::string& name, sh_filter_mode& out) {
  if (name.empty()) return true;
  // What --mode accepts: a name the user typed, and the mode it means.
  static const struct {
    const char* name;
    sh_filter_mode mode;
  } kNames[] = {{"off", SH_FILTER_MODE_OFF},
                {"paper", SH_FILTER_MODE_PAPER},
                {"improved", SH_FILTER_MODE_IMPROVED}};
  for (const auto& n : kNames) {
    if (name == n.name) {
      out = n.mode;
      return true;
    }
  }
  std::fprintf(stderr, "steadyhand: unknown mode '%s' (off, paper or improved)\n", name.c_str());
  return false;
}

bool add_sources(sh_tracker* tracker, const std::vector<std::string>& uris,
                 std::vector<sh_source_id>& ids) {
  for (const auto& uri : uris) {
    sh_source_id id;
    sh_result r = sh_tracker_add_source(tracker, uri.c_str(), &id);
    if (SH_FAILED(r)) {
      report(r, ("adding source '" + uri + "'").c_str());
      return false;
    }
    ids.push_back(id);
  }
  return true;
}

bool all_sources_ended(sh_tracker* tracker, const std::vector<sh_source_id>& ids) {
  for (sh_source_id id : ids) {
    sh_source_status st;
    st.struct_size = sizeof(st);
    if (SH_SUCCEEDED(sh_tracker_get_source_status(tracker, id, &st)) &&
        st.state != SH_SOURCE_FINISHED && st.state != SH_SOURCE_FAILED) {
      return false;
    }
  }
  return true;
}

namespace {
volatile int g_interrupted = 0;
extern "C" void on_signal(int) { g_interrupted = 1; }
}  // namespace

volatile int* install_interrupt_flag() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return &g_interrupted;
}

bool replay_max_to_step(std::string& uri) {
  if (uri.rfind("replay:", 0) != 0) return false;
  size_t q = uri.find('?');
  if (q == std::string::npos) return false;
  // The key as a whole query item: "speed=max" after '?' or '&', ending at '&' or the end.
  for (size_t at = uri.find("speed=max", q); at != std::string::npos;
       at = uri.find("speed=max", at + 1)) {
    char before = uri[at - 1];
    size_t end = at + 9;
    if ((before == '?' || before == '&') &&
        (end == uri.size() || uri[end] == '&' || uri[end] == '#')) {
      uri.replace(at, 9, "speed=step");
      return true;
    }
  }
  return false;
}

}  // namespace steadyhand::cli
