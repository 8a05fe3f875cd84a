// Source URIs: scheme ":" [ "//" authority ] path [ "?" key "=" value ( "&" key "=" value )* ]
// Grammar and per-scheme keys: docs/uris.md.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace steadyhand {

struct Uri {
  std::string text;    ///< the URI as given
  std::string scheme;  ///< lowercase, e.g. "yost"
  bool has_authority = false;
  std::string host;  ///< authority host (natnet://HOST:PORT)
  std::optional<uint16_t> port;
  std::string path;                                        ///< percent-decoded
  std::vector<std::pair<std::string, std::string>> query;  ///< in order, percent-decoded

  /// Parses; throws Error(SH_ERROR_URI) naming the offending part.
  static Uri parse(const std::string& text);
};

/// Throws Error(SH_ERROR_URI, "bad source URI 'TEXT': WHAT"): the one form of every URI error,
/// from the parser, the option getters and the drivers.
[[noreturn]] void throw_bad_uri(const std::string& uri_text, const std::string& what);

/// Typed access to a URI's query with validation: every getter marks its key as known;
/// finish() throws Error(SH_ERROR_URI) naming the first key nobody asked for.
/// Bad values throw Error(SH_ERROR_URI) naming the key and the expected form.
class UriOptions {
 public:
  explicit UriOptions(const Uri& uri);

  bool has(const std::string& key);
  std::string get_string(const std::string& key, const std::string& fallback);
  double get_double(const std::string& key, double fallback, double min, double max);
  int64_t get_int(const std::string& key, int64_t fallback, int64_t min, int64_t max);
  bool get_bool(const std::string& key, bool fallback);
  /// One of `choices`; returns its index.
  int get_choice(const std::string& key, int fallback, std::initializer_list<const char*> choices);
  /// Comma-separated doubles, exactly `count` of them (or 1, which is repeated).
  std::vector<double> get_doubles(const std::string& key, const std::vector<double>& fallback,
                                  size_t count);
  /// Throws if any key was given that no getter asked for, or given twice.
  void finish() const;

 private:
  const std::string* find(const std::string& key);
  const Uri& uri_;
  std::map<std::string, std::string> values_;
  std::map<std::string, bool> used_;
  std::string duplicate_;
};

}  // namespace steadyhand
