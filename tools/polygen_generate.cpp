// polygen generate: placeholder until the gradation library generator lands.
#include <cstdio>

#include "cli_common.hpp"
#include "polygen_commands.hpp"

namespace polydem::polygen {

Command add_generate(CLI::App& app) {
  app.add_subcommand("generate", "build a particle library that follows a sieve gradation (not available yet)");
  return [] {
    std::fprintf(stderr, "polygen: error: 'generate' is not available in this build yet\n");
    return cli::kExitFailure;
  };
}

}  // namespace polydem::polygen
