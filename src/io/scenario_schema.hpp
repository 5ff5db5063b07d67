#pragma once
// The scenario's settings as one table, generated from the field lists (io/scenario_fields.hpp; a
// method's in io/method_NAME.hpp, documented by its io/method_NAME.cpp) and, for the sections with
// structure of their own, the rows written beside them in io/scenario_schema.cpp: configs/README.md's
// settings table is this text (a test fails when the committed file is stale).
#include <string>
#include <vector>

#include "io/field_list.hpp"

namespace hexmpc::io {

/// One row of the settings table.
struct SettingDoc {
  std::string path;   // JSON pointer, e.g. "/controller/kmax"; a section's heading row: "**name**"
  std::string type;   // what it takes, e.g. "integer 1..dim U"
  std::string value;  // the default
  std::string meaning;
};

/// Appends a row per field of `list` under `prefix` (type from its range, default from the
/// struct, meaning from its doc).
template <class S, std::size_t N>
void append_field_docs(std::vector<SettingDoc>& rows, const std::string& prefix,
                       const FieldList<S, N>& list) {
  for (const auto& f : list) {
    rows.push_back({prefix + "/" + f.name, f.type_doc ? f.type_doc : f.type_text(f),
                    f.default_doc ? f.default_doc : f.default_text(), f.doc});
  }
}

/// Every row, in the table's order.
std::vector<SettingDoc> scenario_settings();

/// The rows as a Markdown table (header, separator, one line per row; '|' in a cell escaped).
std::string settings_table_markdown();

/// The markers around the generated table in configs/README.md.
inline constexpr const char* kSettingsTableBegin =
    "<!-- settings table: generated from src/io/scenario_fields.hpp, src/io/method_*.{hpp,cpp} and "
    "src/io/scenario_schema.cpp; "
    "HEXMPC_UPDATE_DOCS=1 hexmpc_tests --gtest_filter='ConfigsReadme.*' rewrites it -->";
inline constexpr const char* kSettingsTableEnd = "<!-- end of the generated settings table -->";

}  // namespace hexmpc::io
