#pragma once
// INI files (Boost.Program_options config-file syntax), read line by line so
// that every error names the file and line; and the text helpers the option
// parser shares with it.
#include <string>
#include <vector>

namespace lwr {

struct IniEntry {
  std::string key, value;
  int line;
};

// Every `name = value` line, `[section]` prefixing the names after it; throws
// OptionError (experiments/scenario/options.h) naming the file and line.
std::vector<IniEntry> readIni(const std::string& path);

// Without leading and trailing white space (including '\r').
std::string trim(const std::string& s);
// The parts between `sep` (an empty string gives one empty part).
std::vector<std::string> split(const std::string& s, char sep);

}  // namespace lwr
