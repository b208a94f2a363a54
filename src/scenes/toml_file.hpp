#pragma once
// The scenes module's TOML readers (scene files, study files) open and parse
// a file one way, with the line of a syntax error in the message.
#include <toml++/toml.h>

#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>

namespace polydem {

/// Parses the `what` file at `path`. Throws std::invalid_argument
/// "PATH: cannot open the WHAT file" or "PATH:LINE: what is wrong".
inline toml::table parse_toml_file(const std::string& path, const std::string& what) {
  if (!std::filesystem::is_regular_file(path)) throw std::invalid_argument(path + ": cannot open the " + what + " file");
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ":" << e.source().begin.line << ": " << e.description();
    throw std::invalid_argument(os.str());
  }
}

}  // namespace polydem
