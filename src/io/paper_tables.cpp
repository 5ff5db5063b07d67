#include "io/paper_tables.hpp"

#include <stdexcept>

namespace hexmpc::io {

PaperCaseDesign paper_case_design(int c, double mass, double gravity) {
  const double mg = mass * gravity;
  using A13 = std::array<double, 13>;
  const A13 s_case1{1, 1, 10, 0.1, 0.1, 0.1, 0.1, 0.1, 0, 0, 25, 25, 0};
  const A13 s_case3{1, 1, 30, 0.1, 0.1, 0.1, 0.1, 0.1, 0, 0, 50, 50, 0};
  const A13 s_spin{1, 1, 1, 0.1, 0.1, 0.1, 0.1, 0.1, 1, 0, 30, 30, 0};
  // One row of Tables 1 and 3 a line:
  // clang-format off
  switch (c) {
    case 0: return {s_case1, {1, 1, 1, 1, 1, 1}, {0.01, 0.01, 0.01, 0.01, 0.01, 0.01},
                    {mg / 6, mg / 6, mg / 6, mg / 6, mg / 6, mg / 6}, false};
    case 1: return {s_case1, {1, 1, 1, 1, 1, 0}, {0.01, 0.01, 0.01, 0.01, 0.01, 0},
                    {mg / 4, mg / 4, 0, mg / 4, mg / 4, 0}, false};
    case 2: return {s_case1, {1, 1, 0, 1, 1, 0}, {0.01, 0.01, 0, 0.01, 0.01, 0},
                    {mg / 4, mg / 4, 0, mg / 4, mg / 4, 0}, false};
    case 3: return {s_case3, {1, 0, 1, 1, 1, 0}, {0.01, 0, 0.01, 0.01, 0.01, 0},
                    {2 * mg / 5, 0, mg / 5, mg / 5, mg / 5, 0}, false};
    case 4: return {s_spin, {0, 1, 1, 1, 1, 0}, {0, 0.01, 0.01, 0.01, 0.01, 0},
                    {0, mg / 4, mg / 4, mg / 4, mg / 4, 0}, true};
    case 5: return {s_case1, {1, 0, 1, 0, 1, 0}, {0.01, 0, 0.01, 0, 0.01, 0},
                    {mg / 3, 0, mg / 3, 0, mg / 3, 0}, false};
    case 6: return {s_spin, {0, 1, 0, 1, 1, 0}, {0, 0.01, 0, 0.01, 0.01, 0},
                    {0, mg / 3, 0, mg / 3, mg / 3, 0}, true};
    case 7: return {s_spin, {0, 1, 1, 1, 0, 0}, {0, 0.01, 0.01, 0.01, 0, 0},
                    {0, mg / 3, mg / 3, mg / 3, 0, 0}, true};
    default: throw std::invalid_argument("paper case must be 0..7");
  }
  // clang-format on
}

SetDesign set_design(const model::RotorFailure& stopped, double mass, double gravity) {
  SetDesign out;
  if (stopped.working_count() == kRotorCount) {
    out.symmetry.paper_case = 0;
    out.design = paper_case_design(0, mass, gravity);
    return out;
  }
  out.symmetry = model::case_symmetry(stopped);
  const PaperCaseDesign of_case = paper_case_design(out.symmetry.paper_case, mass, gravity);
  out.design = of_case;
  for (std::size_t i = 0; i < kRotorCount; ++i) {
    const auto j = static_cast<std::size_t>(out.symmetry.rotor_of_case[i] - 1);
    out.design.input_weights[j] = of_case.input_weights[i];
    out.design.dummy_weights[j] = of_case.dummy_weights[i];
    out.design.input_reference[j] = of_case.input_reference[i];
    out.image = out.image || j != i;
  }
  return out;
}

}  // namespace hexmpc::io
