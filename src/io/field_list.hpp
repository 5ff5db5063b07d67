#pragma once
// One description per field of a settings struct: its JSON key, the member it fills, the range
// it must be in and what it means. A list of them reads a section (read_fields), writes its
// resolved form (write_fields) and documents it: configs/README.md's settings table is generated
// from the lists (io/scenario_schema.hpp; a test fails when the committed table is stale). The
// default is the struct's own member initialiser, so it is written once; a closed set of names
// (an enum) goes through its NameTable, so strings become enums here, at the edge.
//
// A list is a std::array whose length the compiler deduces:
//   inline const std::array kList{field<&S::a>(...), field<&S::b, &kBNames>(...)};
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>

#include "io/json_reader.hpp"
#include "model/named_enum.hpp"

namespace hexmpc::io {

/// What a number must be.
enum class Range { any, positive, non_negative, integer };

template <class S>
struct Field {
  const char* name;          // the JSON key
  Range range = Range::any;  // doubles: any finite, > 0 or >= 0; int and long: integer in [min, max]
  long min = 0, max = 0;
  const char* doc = "";  // what it means: units, the paper's symbol and equation (configs/README.md)
  void (*read)(ObjectReader&, S&, const Field&) = nullptr;
  void (*write)(nlohmann::json&, const S&, const Field&) = nullptr;
  std::string (*type_text)(const Field&) = nullptr;  // the docs' "type" column, from the range
  std::string (*default_text)() = nullptr;           // the docs' "default" column, from S{}
  const char* default_doc = nullptr;  // the default where it is not S{}'s (it depends on the case, ...)
  const char* type_doc = nullptr;     // the type where the range does not say it all (checked elsewhere)

  /// The same field, documented with this default (set before the list is read).
  constexpr Field defaults(const char* text) const {
    Field f = *this;
    f.default_doc = text;
    return f;
  }
  /// The same field, documented as taking this (a check beyond the range, made elsewhere).
  constexpr Field accepts(const char* text) const {
    Field f = *this;
    f.type_doc = text;
    return f;
  }
};

namespace detail {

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

/// A number as the docs show it: the shortest text that reads back the same double.
inline std::string doc_number(double x) {
  char buf[32];
  if (x == std::floor(x) && std::abs(x) < 1e15) {  // 1000, not 1e3
    std::snprintf(buf, sizeof buf, "%.0f", x);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  std::string s = buf;
  const auto e = s.find('e');
  if (e != std::string::npos) {  // 1e-08 -> 1e-8
    std::size_t d = e + 1;
    if (d < s.size() && (s[d] == '-' || s[d] == '+')) ++d;
    while (d + 1 < s.size() && s[d] == '0') s.erase(d, 1);
    if (s[e + 1] == '+') s.erase(e + 1, 1);
  }
  return s;
}

inline std::string doc_integer(long n) { return n == 9007199254740991L ? "2^53 - 1" : std::to_string(n); }

template <class T>
std::string doc_value(const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_integral_v<T>) {
    return std::to_string(v);
  } else if constexpr (is_double_array<T>::value) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + doc_number(v[i]);
    return s + "]";
  } else {
    return doc_number(v);
  }
}

template <class T, class S>
std::string doc_type(const Field<S>& f) {
  if constexpr (std::is_same_v<T, bool>) {
    return "boolean";
  } else if constexpr (std::is_integral_v<T>) {
    return "integer " + doc_integer(f.min) + ".." + doc_integer(f.max);
  } else {
    const char* bound = f.range == Range::positive ? " > 0" : f.range == Range::non_negative ? " >= 0" : "";
    if constexpr (is_double_array<T>::value) {
      return std::to_string(std::tuple_size_v<T>) + " numbers" + bound;
    } else {
      return std::string("number") + bound;
    }
  }
}

/// "`"a"` or `"b"`", "`"a"`, `"b"` or `"c"`".
template <class E, std::size_t N>
std::string doc_names(const NameTable<E, N>& table) {
  std::string s;
  for (std::size_t i = 0; i < N; ++i) {
    s += i == 0 ? "" : i + 1 == N ? " or " : ", ";
    s += "`\"" + std::string(table[i].name) + "\"`";
  }
  return s;
}

}  // namespace detail

/// The field for member M of a struct (double, int, long, std::uint64_t, bool or an array of
/// doubles: Range::non_negative for weights), e.g.
/// field<&SolverSettings::N>("N", Range::integer, 1, 100000, "grid points").
template <auto M>
constexpr Field<typename detail::member_of<M>::Struct> field(const char* name, Range range, long min,
                                                             long max, const char* doc) {
  using S = typename detail::member_of<M>::Struct;
  using T = typename detail::member_of<M>::Type;
  Field<S> f{name, range, min, max, doc};
  f.read = [](ObjectReader& r, S& s, const Field<S>& d) {
    T& v = s.*M;
    if constexpr (std::is_same_v<T, bool>) {
      v = r.boolean(d.name, v);
    } else if constexpr (std::is_integral_v<T>) {
      v = static_cast<T>(r.integer(d.name, static_cast<long>(v), d.min, d.max));
    } else if constexpr (detail::is_double_array<T>::value) {
      v = r.fixed<std::tuple_size_v<T>>(d.name, v);
      for (std::size_t i = 0; i < v.size() && d.range == Range::non_negative; ++i) {
        if (v[i] < 0)
          r.fail(d.name,
                 "expected weights >= 0, element " + std::to_string(i) + " is " + std::to_string(v[i]));
      }
    } else {
      static_assert(std::is_same_v<T, double>, "a field is a double, an int, a long or a bool");
      v = d.range == Range::positive       ? r.positive(d.name, v)
          : d.range == Range::non_negative ? r.non_negative(d.name, v)
                                           : r.number(d.name, v);
    }
  };
  f.write = [](nlohmann::json& j, const S& s, const Field<S>& d) {
    if constexpr (detail::is_double_array<T>::value) {
      j[d.name] = nlohmann::json::array();
      for (double x : s.*M) j[d.name].push_back(x);
    } else {
      j[d.name] = s.*M;
    }
  };
  f.type_text = [](const Field<S>& d) { return detail::doc_type<T>(d); };
  f.default_text = [] { return detail::doc_value(S{}.*M); };
  return f;
}

/// The field for an enum member M named by the NameTable *Names (read as one of its names,
/// written as the name), e.g. field<&SolverSettings::method, &solver::kMethodNames>("method", "...").
template <auto M, auto Names>
constexpr Field<typename detail::member_of<M>::Struct> field(const char* name, const char* doc) {
  using S = typename detail::member_of<M>::Struct;
  using T = typename detail::member_of<M>::Type;
  static_assert(std::is_enum_v<T>, "a named field is an enum");
  Field<S> f{name, Range::any, 0, 0, doc};
  f.read = [](ObjectReader& r, S& s, const Field<S>& d) { s.*M = r.named(d.name, s.*M, *Names); };
  f.write = [](nlohmann::json& j, const S& s, const Field<S>& d) {
    j[d.name] = std::string(name_of(*Names, s.*M));
  };
  f.type_text = [](const Field<S>&) { return detail::doc_names(*Names); };
  f.default_text = [] { return "`\"" + std::string(name_of(*Names, S{}.*M)) + "\"`"; };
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

/// Whether the list has a field of this key.
template <class S, std::size_t N>
bool has_field(const FieldList<S, N>& fields, std::string_view key) {
  for (const auto& f : fields)
    if (key == f.name) return true;
  return false;
}

}  // namespace hexmpc::io
