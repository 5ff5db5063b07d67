#include "app/commands.hpp"
#include "app/exit_codes.hpp"

namespace hexmpc::app {
// Being written in this session; replaced before commit.
void add_run_command(CLI::App& app, CommandContext& ctx) {
  auto* sub = app.add_subcommand("run", "Run one scenario");
  sub->callback([&ctx] { ctx.action = [] { return static_cast<int>(kExitInternal); }; });
}
void add_validate_command(CLI::App& app, CommandContext& ctx) {
  auto* sub = app.add_subcommand("validate", "Validate one scenario");
  sub->callback([&ctx] { ctx.action = [] { return static_cast<int>(kExitInternal); }; });
}
}  // namespace hexmpc::app
