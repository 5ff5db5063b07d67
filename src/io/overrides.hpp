#pragma once
// JSON pointers into a scenario document, walked one reference token at a time: the --set
// overrides (io::apply_override, declared in io/scenario.hpp and defined beside value_at) and the
// look-ups of a sweep's pointers. Neither lets an index beyond an array's end allocate anything.
//
// An override replaces an existing element or appends one at an array's end ("-" or the index
// equal to the size), and nothing else: a pointer through a missing element, or an index beyond
// the end, is an InputError naming the pointer. Missing objects on the way are created, as in
// --set /cost/yaw_rate_reference/w3bar=-8 (a null on the way becomes an object, as nlohmann's
// pointers make it); the parent of the last token must be an object or an array.
#include <nlohmann/json.hpp>
#include <string>

namespace hexmpc::io {

/// What doc holds at the JSON pointer, or nullptr when it holds nothing there: a missing key, a
/// token that is not the index of one of an array's elements, or a token into a number, string,
/// boolean or null. Reads only. A malformed pointer is an InputError of file naming it.
const nlohmann::json* value_at(const nlohmann::json& doc, const std::string& pointer,
                               const std::string& file);

}  // namespace hexmpc::io
