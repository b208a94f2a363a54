#pragma once
// Shared conventions of the command-line tools: bad input is reported as one
// line "<tool>: error: <what>" on stderr with exit code 2.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>

namespace polydem::cli {

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

/// Input the user can fix (bad file, key or value): exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Runs a tool body, mapping exceptions to exit codes with a one-line message.
inline int run_tool(const char* tool, CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    return kExitBadInput;
  }
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: failed: %s\n", tool, e.what());
    return kExitFailure;
  }
}

}  // namespace polydem::cli
