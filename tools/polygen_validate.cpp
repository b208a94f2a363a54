#include "cli_common.hpp"
#include "polygen_commands.hpp"
namespace polydem::polygen {
Command add_validate(CLI::App& app) {
  app.add_subcommand("validate", "volume validation of the paper's gradation correction");
  return [] { return 1; };
}
}  // namespace polydem::polygen
