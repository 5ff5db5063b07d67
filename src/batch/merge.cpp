#include "batch/merge.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "batch/results_csv.hpp"
#include "io/atomic_file.hpp"
#include "io/errors.hpp"
#include "io/json_reader.hpp"

namespace hexmpc::batch {

namespace fs = std::filesystem;

namespace {

bool same_result(const std::vector<std::string>& header, const std::vector<std::string>& a,
                 const std::vector<std::string>& b) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (!timing_columns().count(header[i]) && a[i] != b[i]) return false;
  return true;
}

}  // namespace

MergeReport merge_results(const std::vector<fs::path>& inputs, const fs::path& out, const Expansion* expected) {
  MergeReport rep;
  rep.inputs = inputs.size();
  std::vector<std::string> header;
  std::map<std::string, std::vector<std::string>> rows;
  std::set<std::size_t> totals;
  bool all_have_record = true;
  for (const auto& in : inputs) {
    const bool dir = fs::is_directory(in);
    const fs::path file = dir ? in / "results.csv" : in;
    const ResultsTable t = read_results(file);
    if (t.torn_tail) rep.torn_inputs.push_back(file.string());
    if (header.empty()) header = t.header;
    else if (t.header != header) throw io::InputError(file.string(), "line 1", "the columns differ from those of " + inputs.front().string());
    const fs::path record = (dir ? in : in.parent_path()) / "sweep.json";
    if (fs::exists(record)) {
      const auto j = io::read_json_file(record);
      if (j.contains("total_runs") && j["total_runs"].is_number_unsigned()) totals.insert(j["total_runs"].get<std::size_t>());
    } else {
      all_have_record = false;
    }
    for (const auto& r : t.rows) {
      ++rep.rows_read;
      const auto [it, fresh] = rows.emplace(r[0], r);
      if (fresh) continue;
      if (same_result(header, it->second, r)) ++rep.identical_duplicates;
      else if (std::find(rep.conflicts.begin(), rep.conflicts.end(), r[0]) == rep.conflicts.end()) rep.conflicts.push_back(r[0]);
    }
  }
  if (header.empty()) throw io::InputError(inputs.empty() ? "" : inputs.front().string(), "", "no results header");

  std::vector<const std::vector<std::string>*> order;
  if (expected) {
    rep.expected_total = expected->runs.size();
    std::set<std::string> ids;
    for (const auto& run : expected->runs) {
      ids.insert(run.id);
      const auto it = rows.find(run.id);
      if (it == rows.end()) rep.missing.push_back(run.id);
      else order.push_back(&it->second);
    }
    for (const auto& [id, row] : rows)
      if (!ids.count(id)) rep.unknown.push_back(id);
    for (const auto& id : rep.unknown) order.push_back(&rows.at(id));
  } else {
    if (all_have_record && totals.size() == 1) rep.expected_total = *totals.begin();
    for (const auto& [id, row] : rows) order.push_back(&row);
  }
  if (!rep.conflicts.empty()) return rep;
  io::AtomicFile f(out);
  f.stream() << csv_line(header);
  for (const auto* r : order) f.stream() << csv_line(*r);
  f.commit();
  rep.rows_written = order.size();
  return rep;
}

}  // namespace hexmpc::batch
