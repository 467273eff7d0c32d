#include "experiments/scenario/ini.h"

#include <fstream>

#include "experiments/scenario/options.h"

namespace lwr {

std::string trim(const std::string& s) {
  const char* space = " \t\r\n\f\v";  // '\r': INI files written on Windows
  const std::size_t begin = s.find_first_not_of(space);
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(space) - begin + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts(1);
  for (char c : s) {
    if (c == sep)
      parts.emplace_back();
    else
      parts.back() += c;
  }
  return parts;
}

std::vector<IniEntry> readIni(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw OptionError(path + ": cannot open the file");
  std::vector<IniEntry> entries;
  std::string raw, prefix;
  for (int line = 1; std::getline(in, raw); ++line) {
    const std::string where = path + ":" + std::to_string(line);
    std::string s = trim(raw.substr(0, raw.find('#')));  // '#' comments anywhere, as Boost
    if (s.empty()) continue;
    if (s.front() == '[' && s.back() == ']' && !trim(s.substr(1, s.size() - 2)).empty()) {
      prefix = trim(s.substr(1, s.size() - 2)) + ".";
      continue;
    }
    const std::size_t eq = s.find('=');
    if (eq == std::string::npos || trim(s.substr(0, eq)).empty())
      throw OptionError(where + ": malformed line '" + s + "'; allowed: 'name = value' or '[section]'");
    entries.push_back({prefix + trim(s.substr(0, eq)), trim(s.substr(eq + 1)), line});
  }
  return entries;
}

}  // namespace lwr
