#include "io/json_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace hexmpc::io {

namespace {

std::string escape_pointer_token(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

// A number as text: dump() writes NaN and infinities as null (they come only from a document built
// in memory, e.g. a Python dict; a file cannot hold them).
std::string number_text(const json& v) {
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (std::isnan(d)) return "NaN";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  }
  return v.dump();
}

}  // namespace

json parse_json_strict(const std::string& text, const std::string& file) {
  // Frames of the objects and arrays being parsed: their keys so far and the path to them.
  struct Frame {
    bool is_object;
    std::set<std::string> keys;
    std::string path;
    std::string last_key;
    std::size_t next_index = 0;  // arrays: the index of the element being read
  };
  std::vector<Frame> stack;
  std::string duplicate;  // path of the first duplicate key
  auto child_path = [&]() -> std::string {
    if (stack.empty()) return "";
    const Frame& f = stack.back();
    return f.path + "/" + (f.is_object ? escape_pointer_token(f.last_key) : std::to_string(f.next_index));
  };
  auto open = [&](bool is_object) {
    const std::string path = child_path();
    // Each frame keeps its path, so depth d costs O(d^2) bytes: a 400 kB file of '[' took
    // gigabytes. No scenario or sweep comes near this depth.
    if (stack.size() >= kMaxJsonDepth) {
      throw InputError(
          file, path,
          "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels of objects and arrays");
    }
    if (!stack.empty() && !stack.back().is_object) ++stack.back().next_index;
    stack.push_back({is_object, {}, path, {}, 0});
  };
  json::parser_callback_t cb = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        open(true);
        break;
      case json::parse_event_t::array_start:
        open(false);
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        stack.pop_back();
        break;
      case json::parse_event_t::key: {
        Frame& f = stack.back();
        f.last_key = parsed.get<std::string>();
        if (!f.keys.insert(f.last_key).second && duplicate.empty()) duplicate = child_path();
        break;
      }
      case json::parse_event_t::value:
        if (!stack.empty() && !stack.back().is_object) ++stack.back().next_index;
        break;
    }
    return true;
  };
  json j;
  try {
    j = json::parse(text, cb, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line 3, column 5: ..."
    std::string what = e.what();
    const auto at = what.find("] ");
    throw InputError(file, "", "invalid JSON: " + (at == std::string::npos ? what : what.substr(at + 2)));
  } catch (const json::out_of_range& e) {
    // A number that overflows a double (e.g. 1e999) while reading the value at the current key.
    std::string what = e.what();
    const auto at = what.find("] ");
    throw InputError(
        file, child_path(),
        "expected a finite number (" + (at == std::string::npos ? what : what.substr(at + 2)) + ")");
  }
  if (!duplicate.empty()) throw InputError(file, duplicate, "duplicate key (each key may appear once)");
  return j;
}

json read_json_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path.string(), "", "no such file");
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path.string(), "", "is a directory, expected a JSON file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot be opened for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_json_strict(ss.str(), path.string());
}

std::string describe(const json& v) {
  switch (v.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return std::string("the boolean ") + (v.get<bool>() ? "true" : "false");
    // A --set VALUE that is not JSON becomes a string as given, so it may hold invalid UTF-8:
    // dump() would throw for it; replace such bytes with U+FFFD in the message.
    case json::value_t::string:
      return "the string " + v.dump(-1, ' ', false, json::error_handler_t::replace);
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
      return "the number " + number_text(v);
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "an array of " + std::to_string(v.size());
    default:
      return "an unsupported value";
  }
}

double finite_number(const json& v, const std::string& file, const std::string& path) {
  if (!v.is_number()) throw InputError(file, path, "expected a number, got " + describe(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(file, path, "expected a finite number, got " + number_text(v));
  return d;
}

ObjectReader::ObjectReader(const json& value, std::string file, std::string path)
    : v_(value), file_(std::move(file)), path_(std::move(path)) {
  if (!v_.is_object() && !v_.is_null()) {
    throw InputError(file_, path_.empty() ? "/" : path_, "expected an object, got " + describe(v_));
  }
}

bool ObjectReader::has(const std::string& key) const { return v_.is_object() && v_.contains(key); }

const json* ObjectReader::get(const std::string& key) {
  known_.insert(key);
  if (!has(key)) return nullptr;
  return &v_.at(key);
}

void ObjectReader::fail(const std::string& key, const std::string& message) const {
  throw InputError(file_, key.empty() ? path_ : child_path(key), message);
}

double ObjectReader::number(const std::string& key, double fallback) {
  const json* v = get(key);
  return v ? finite_number(*v, file_, child_path(key)) : fallback;
}

double ObjectReader::positive(const std::string& key, double fallback) {
  const double d = number(key, fallback);
  if (!(d > 0)) fail(key, "expected a number > 0, got " + (has(key) ? v_.at(key).dump() : std::to_string(d)));
  return d;
}

double ObjectReader::non_negative(const std::string& key, double fallback) {
  const double d = number(key, fallback);
  if (!(d >= 0))
    fail(key, "expected a number >= 0, got " + (has(key) ? v_.at(key).dump() : std::to_string(d)));
  return d;
}

long ObjectReader::integer(const std::string& key, long fallback, long min, long max) {
  const json* v = get(key);
  if (!v) return fallback;
  long n = 0;
  if (v->is_number_integer() || v->is_number_unsigned()) {
    if (v->is_number_unsigned() && v->get<unsigned long long>() > static_cast<unsigned long long>(max)) {
      fail(key,
           "expected an integer " + std::to_string(min) + ".." + std::to_string(max) + ", got " + v->dump());
    }
    n = v->get<long>();
  } else if (v->is_number_float() && std::isfinite(v->get<double>()) &&
             std::floor(v->get<double>()) == v->get<double>() && std::abs(v->get<double>()) < 1e15) {
    n = static_cast<long>(v->get<double>());
  } else {
    fail(key, "expected an integer, got " + describe(*v));
  }
  if (n < min || n > max) {
    fail(key, "expected an integer " + std::to_string(min) + ".." + std::to_string(max) + ", got " +
                  std::to_string(n));
  }
  return n;
}

bool ObjectReader::boolean(const std::string& key, bool fallback) {
  const json* v = get(key);
  if (!v) return fallback;
  if (!v->is_boolean()) fail(key, "expected true or false, got " + describe(*v));
  return v->get<bool>();
}

std::string ObjectReader::string(const std::string& key, const std::string& fallback) {
  const json* v = get(key);
  if (!v) return fallback;
  if (!v->is_string()) fail(key, "expected a string, got " + describe(*v));
  try {
    (void)v->dump();  // the summary echoes it: reject invalid UTF-8 now (only a --set VALUE can hold it)
  } catch (const json::type_error&) {
    fail(key, "expected a string of valid UTF-8, got " + describe(*v));
  }
  return v->get<std::string>();
}

std::string ObjectReader::choice(const std::string& key, const std::string& fallback,
                                 const std::vector<std::string>& allowed) {
  const std::string s = string(key, fallback);
  for (const auto& a : allowed)
    if (a == s) return s;
  std::string list;
  for (std::size_t i = 0; i < allowed.size(); ++i) list += (i ? ", " : "") + ("\"" + allowed[i] + "\"");
  fail(key, "expected one of " + list + ", got \"" + s + "\"");
}

std::vector<double> ObjectReader::numbers(const std::string& key, std::size_t count,
                                          const std::vector<double>& fallback) {
  const json* v = get(key);
  if (!v) return fallback;
  if (!v->is_array() || v->size() != count) {
    fail(key, "expected " + std::to_string(count) + " numbers, got " +
                  (v->is_array() ? std::to_string(v->size()) : describe(*v)));
  }
  std::vector<double> out(count);
  for (std::size_t i = 0; i < count; ++i)
    out[i] = finite_number((*v)[i], file_, child_path(key) + "/" + std::to_string(i));
  return out;
}

ObjectReader ObjectReader::object(const std::string& key) {
  const json* v = get(key);
  static const json kNull;
  return ObjectReader(v ? *v : kNull, file_, child_path(key));
}

void ObjectReader::finish() const {
  finish("", [](const std::string&) { return std::string(); });
}

void ObjectReader::finish(const std::string& variant,
                          const std::function<std::string(const std::string&)>& owner) const {
  if (!v_.is_object()) return;
  for (const auto& [key, value] : v_.items()) {
    if (known_.count(key)) continue;
    std::string list;
    for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
    const std::string elsewhere = owner(key);
    if (elsewhere.empty()) {
      throw InputError(file_, child_path(key), "unknown key (this object accepts: " + list + ")");
    }
    throw InputError(file_, child_path(key),
                     "unknown key: " + key + " is a setting of " + elsewhere + " (this object, " + variant +
                         ", accepts: " + list + ")");
  }
}

}  // namespace hexmpc::io
