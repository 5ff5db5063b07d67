#pragma once
// One description per field of a settings struct: its JSON key, the member it fills, the range
// it must be in and what it means. A list of them reads a section (read_fields), writes its
// resolved form (write_fields) and names it in the docs (a test checks configs/README.md). The
// default is the struct's own member initialiser, so it is written once.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <tuple>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "io/json_reader.hpp"

namespace hexmpc::io {

/// What a number must be.
enum class Range { any, positive, non_negative, integer };

template <class S>
struct Field {
  const char* name;          // the JSON key
  Range range = Range::any;  // doubles: any finite, > 0 or >= 0; int and long: integer in [min, max]
  long min = 0, max = 0;
  const char* doc = "";      // units, the paper's symbol and equation
  void (*read)(ObjectReader&, S&, const Field&) = nullptr;
  void (*write)(nlohmann::json&, const S&, const Field&) = nullptr;
};

template <class T>
struct is_double_array : std::false_type {};
template <std::size_t N>
struct is_double_array<std::array<double, N>> : std::true_type {};

template <auto Member>
struct member_of;
template <class S, class T, T S::*M>
struct member_of<M> {
  using Struct = S;
  using Type = T;
};

/// The field for member M of a struct (double, int, long, std::uint64_t, bool or an array of
/// doubles: Range::non_negative for weights), e.g.
/// field<&SolverSettings::N>("N", Range::integer, 1, 100000, "grid points").
template <auto M>
constexpr Field<typename member_of<M>::Struct> field(const char* name, Range range, long min, long max, const char* doc) {
  using S = typename member_of<M>::Struct;
  using T = typename member_of<M>::Type;
  Field<S> f{name, range, min, max, doc};
  f.read = [](ObjectReader& r, S& s, const Field<S>& d) {
    T& v = s.*M;
    if constexpr (std::is_same_v<T, bool>) {
      v = r.boolean(d.name, v);
    } else if constexpr (std::is_integral_v<T>) {
      v = static_cast<T>(r.integer(d.name, static_cast<long>(v), d.min, d.max));
    } else if constexpr (is_double_array<T>::value) {
      v = r.fixed<std::tuple_size_v<T>>(d.name, v);
      for (std::size_t i = 0; i < v.size() && d.range == Range::non_negative; ++i) {
        if (v[i] < 0) r.fail(d.name, "expected weights >= 0, element " + std::to_string(i) + " is " + std::to_string(v[i]));
      }
    } else {
      static_assert(std::is_same_v<T, double>, "a field is a double, an int, a long or a bool");
      v = d.range == Range::positive ? r.positive(d.name, v)
          : d.range == Range::non_negative ? r.non_negative(d.name, v) : r.number(d.name, v);
    }
  };
  f.write = [](nlohmann::json& j, const S& s, const Field<S>& d) {
    if constexpr (is_double_array<T>::value) {
      j[d.name] = nlohmann::json::array();
      for (double x : s.*M) j[d.name].push_back(x);
    } else {
      j[d.name] = s.*M;
    }
  };
  return f;
}

template <class S, std::size_t N>
using FieldList = std::array<Field<S>, N>;

/// Reads every field of the list into `s`; an absent key keeps the value already in `s` (the
/// default). Does not finish() the reader: a section may have more keys.
template <class S, std::size_t N>
void read_fields(ObjectReader& r, S& s, const FieldList<S, N>& fields) {
  for (const auto& f : fields) f.read(r, s, f);
}

/// Writes every field of the list from `s` into the object `j`.
template <class S, std::size_t N>
void write_fields(nlohmann::json& j, const S& s, const FieldList<S, N>& fields) {
  for (const auto& f : fields) f.write(j, s, f);
}

}  // namespace hexmpc::io
