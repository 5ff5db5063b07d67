#pragma once
// The scenario's settings as one table, generated from the field lists (io/scenario_fields*.hpp)
// and, for the sections with structure of their own, the rows written beside them here:
// configs/README.md's settings table is this text (a test fails when the committed file is stale).
#include <string>
#include <vector>

namespace hexmpc::io {

/// One row of the settings table.
struct SettingDoc {
  std::string path;   // JSON pointer, e.g. "/controller/kmax"; a section's heading row: "**name**"
  std::string type;   // what it takes, e.g. "integer 1..dim U"
  std::string value;  // the default
  std::string meaning;
};

/// Every row, in the table's order.
std::vector<SettingDoc> scenario_settings();

/// The rows as a Markdown table (header, separator, one line per row; '|' in a cell escaped).
std::string settings_table_markdown();

/// The markers around the generated table in configs/README.md.
inline constexpr const char* kSettingsTableBegin =
    "<!-- settings table: generated from src/io/scenario_fields*.hpp and src/io/scenario_schema.cpp; "
    "HEXMPC_UPDATE_DOCS=1 hexmpc_tests --gtest_filter='ConfigsReadme.*' rewrites it -->";
inline constexpr const char* kSettingsTableEnd = "<!-- end of the generated settings table -->";

}  // namespace hexmpc::io
