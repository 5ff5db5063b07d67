// --set overrides and pointer look-ups, walked token by token (see overrides.hpp): nlohmann's
// json_pointer only parses the pointer here, since operator[] with one pads an array with nulls up
// to any index it is given (--set /cost/state_weights/20000000/x=1 took 1.36 GB to refuse).
#include "io/overrides.hpp"

#include <charconv>
#include <vector>

#include "io/errors.hpp"
#include "io/json_reader.hpp"
#include "io/scenario.hpp"

namespace hexmpc::io {

using nlohmann::json;

namespace {

constexpr std::size_t kNoPosition = static_cast<std::size_t>(-1);

// The pointer's reference tokens, unescaped (RFC 6901: ~1 is '/', ~0 is '~').
std::vector<std::string> tokens_of(const std::string& pointer, const std::string& file,
                                   const std::string& context) {
  try {
    json::json_pointer p(pointer);
    std::vector<std::string> tokens;
    for (; !p.empty(); p.pop_back()) tokens.push_back(p.back());
    return {tokens.rbegin(), tokens.rend()};
  } catch (const json::exception& e) {
    throw InputError(file, pointer, context + "invalid JSON pointer (" + e.what() + ")");
  }
}

// Whether a token is written as an array index: digits without a leading zero (RFC 6901), or "-".
bool index_token(const std::string& token) {
  if (token == "-") return true;
  const bool digits = !token.empty() && token.find_first_not_of("0123456789") == std::string::npos;
  return digits && (token.size() == 1 || token[0] != '0');
}

// The element a token names in an array of n: an index 0..n-1, or with append also the end, n
// ("-" or the index n). kNoPosition for anything else.
std::size_t array_position(const std::string& token, std::size_t n, bool append) {
  if (token == "-") return append ? n : kNoPosition;
  if (!index_token(token)) return kNoPosition;
  unsigned long long i = 0;  // an index too large for it is beyond any array's end
  if (std::from_chars(token.data(), token.data() + token.size(), i).ec != std::errc()) return kNoPosition;
  return i < n || (append && i == n) ? static_cast<std::size_t>(i) : kNoPosition;
}

// Where the first k tokens of the pointer lead, as written in it ("the document" for none).
std::string where(const std::string& pointer, std::size_t k) {
  if (k == 0) return "the document";
  std::size_t end = 0;
  for (std::size_t i = 1; i <= k && end != std::string::npos; ++i) end = pointer.find('/', end + 1);
  return pointer.substr(0, end);
}

[[noreturn]] void refuse_position(const std::string& file, const std::string& pointer, std::size_t k,
                                  const std::string& token, std::size_t n, bool last) {
  const bool index = index_token(token);
  const std::string at = where(pointer, k), size = std::to_string(n);
  std::string why;
  if (last) {
    why = n == 0 ? "an override appends to an empty array: 0 or -"
                 : "an override replaces an element, 0.." + std::to_string(n - 1) +
                       ", or appends one at the end, " + size + " or -";
  } else {
    why = n == 0 ? "an empty array has no element to pass through"
                 : "a pointer passes only through an existing element, 0.." + std::to_string(n - 1);
  }
  throw InputError(file, pointer,
                   std::string("--set: ") + (index ? "index out of range" : "not an index") +
                       " of an array of " + size + " at " + at + " (" + why + ")");
}

}  // namespace

const json* value_at(const json& doc, const std::string& pointer, const std::string& file) {
  const json* node = &doc;
  for (const std::string& token : tokens_of(pointer, file, "")) {
    if (node->is_object()) {
      const auto it = node->find(token);
      if (it == node->end()) return nullptr;
      node = &*it;
    } else if (node->is_array()) {
      const std::size_t k = array_position(token, node->size(), false);
      if (k == kNoPosition) return nullptr;
      node = &(*node)[k];
    } else {
      return nullptr;
    }
  }
  return node;
}

void apply_override(json& doc, const std::string& assignment, const std::string& file) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || assignment.empty() || assignment[0] != '/') {
    throw InputError(file, "", "--set expects /json/pointer=VALUE, got \"" + assignment + "\"");
  }
  const std::string pointer = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  json value;
  try {
    value = parse_json_strict(text, "--set " + pointer);
  } catch (const InputError&) {
    value = text;  // not JSON: a plain string, e.g. --set /controller/model=euler
  }
  apply_override(doc, pointer, std::move(value), file);
}

void apply_override(json& doc, const std::string& pointer, json value, const std::string& file) {
  const std::vector<std::string> tokens = tokens_of(pointer, file, "--set: ");
  if (tokens.empty()) {  // "": the whole document
    doc = std::move(value);
    return;
  }
  json* node = &doc;
  for (std::size_t k = 0; k + 1 < tokens.size(); ++k) {  // down to the parent of the last token
    if (node->is_null()) *node = json::object();
    if (node->is_object()) {
      const auto it = node->find(tokens[k]);
      // A missing parent object, created: "--set /cost/yaw_rate_reference/w3bar=-8".
      node = it != node->end() ? &*it : &((*node)[tokens[k]] = json::object());
    } else if (node->is_array()) {
      const std::size_t i = array_position(tokens[k], node->size(), false);
      if (i == kNoPosition) refuse_position(file, pointer, k, tokens[k], node->size(), false);
      node = &(*node)[i];
    } else {
      throw InputError(file, pointer,
                       "--set: " + where(pointer, k) + " is " + describe(*node) + ", not an object or array");
    }
  }
  json& parent = *node;
  const std::string& last = tokens.back();
  if (parent.is_object()) {
    parent[last] = std::move(value);
  } else if (parent.is_array()) {
    const std::size_t i = array_position(last, parent.size(), true);
    if (i == kNoPosition) refuse_position(file, pointer, tokens.size() - 1, last, parent.size(), true);
    if (i == parent.size()) {
      parent.push_back(std::move(value));
    } else {
      parent[i] = std::move(value);
    }
  } else {
    throw InputError(file, pointer, "--set: the parent is " + describe(parent) + ", not an object or array");
  }
}

}  // namespace hexmpc::io
