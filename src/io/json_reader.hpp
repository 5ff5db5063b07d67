#pragma once
// Strict reading of JSON objects: every key must be known, every value of the expected type and
// finite, and every error names the file, the JSON path and what was expected.
#include <array>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "io/errors.hpp"
#include "model/named_enum.hpp"

namespace hexmpc::io {

using nlohmann::json;

/// Objects and arrays nested deeper than this are an InputError (scenarios and sweeps need < 10).
inline constexpr std::size_t kMaxJsonDepth = 64;

/// Parses JSON text, rejecting duplicate keys (nlohmann would keep the last silently) and nesting
/// deeper than kMaxJsonDepth.
json parse_json_strict(const std::string& text, const std::string& file);
/// Reads and parses a file; a missing or unreadable file is an InputError naming it.
json read_json_file(const std::filesystem::path& path);

/// A short description of a JSON value's type for messages ("a string", "an array of 12").
std::string describe(const json& v);

class ObjectReader {
 public:
  /// `value` must be an object (or null, read as an empty object when `optional` is true).
  ObjectReader(const json& value, std::string file, std::string path);
  ~ObjectReader() = default;

  bool has(const std::string& key) const;
  std::string child_path(const std::string& key) const { return path_ + "/" + key; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  /// Marks the key as known and returns its value (nullptr when absent).
  const json* get(const std::string& key);

  double number(const std::string& key, double fallback);
  double positive(const std::string& key, double fallback);
  double non_negative(const std::string& key, double fallback);
  long integer(const std::string& key, long fallback, long min, long max);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed);
  /// choice() over a closed set's name table, returning its value: the one place a name is read.
  template <class E, std::size_t N>
  E named(const std::string& key, E fallback, const NameTable<E, N>& table) {
    return *value_named(table, choice(key, std::string(name_of(table, fallback)), names_of(table)));
  }
  std::vector<double> numbers(const std::string& key, std::size_t count, const std::vector<double>& fallback);
  template <std::size_t N>
  std::array<double, N> fixed(const std::string& key, const std::array<double, N>& fallback) {
    const auto v = numbers(key, N, std::vector<double>(fallback.begin(), fallback.end()));
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = v[i];
    return out;
  }
  ObjectReader object(const std::string& key);

  /// Throws on any key that was never asked for, listing the keys this object accepts.
  void finish() const;
  /// finish() for an object whose keys depend on a choice made in it (its "type"): `owner(key)`
  /// names the choice an unknown key belongs to, e.g. `/controller/type = "cgmres"` ("": none),
  /// and the message says so, with `variant` saying what this object is (`of type "open_loop"`).
  void finish(const std::string& variant, const std::function<std::string(const std::string&)>& owner) const;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

 private:
  const json& v_;
  std::string file_, path_;
  std::set<std::string> known_;
};

double finite_number(const json& v, const std::string& file, const std::string& path);

}  // namespace hexmpc::io
