#include "experiments/scenario/ini.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>
#include <system_error>

#include "experiments/scenario/option_error.h"

namespace lwr {

std::string trim(const std::string& s) {
  const char* space = " \t\r\n\f\v";  // '\r': INI files written on Windows
  const std::size_t begin = s.find_first_not_of(space);
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(space) - begin + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  // One allocation per piece: grid lines may hold millions of values.
  std::vector<std::string> parts;
  parts.reserve(static_cast<std::size_t>(std::count(s.begin(), s.end(), sep)) + 1);
  std::size_t begin = 0;
  for (std::size_t end; (end = s.find(sep, begin)) != std::string::npos; begin = end + 1)
    parts.emplace_back(s, begin, end - begin);
  parts.emplace_back(s, begin, std::string::npos);
  return parts;
}

NumberSyntax parseNumber(const std::string& text, double& v) {
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;  // from_chars rejects a leading '+'
  auto r = std::from_chars(first, last, v, std::chars_format::general);
  if (r.ptr != last || first == last) return NumberSyntax::NotANumber;
  if (r.ec == std::errc::result_out_of_range) return NumberSyntax::BeyondDouble;  // 1e999, 1e-999
  return r.ec == std::errc() ? NumberSyntax::Ok : NumberSyntax::NotANumber;
}

std::vector<IniEntry> parseIni(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::vector<IniEntry> entries;
  std::string raw, section;
  for (int line = 1; std::getline(in, raw); ++line) {
    const std::string where = source + ":" + std::to_string(line);
    std::string s = trim(raw.substr(0, raw.find('#')));  // '#' comments anywhere, as Boost
    if (s.empty()) continue;
    if (s.front() == '[' && s.back() == ']' && !trim(s.substr(1, s.size() - 2)).empty()) {
      section = trim(s.substr(1, s.size() - 2));
      continue;
    }
    const std::size_t eq = s.find('=');
    if (eq == std::string::npos || trim(s.substr(0, eq)).empty())
      throw OptionError(where + ": malformed line '" + s + "'; allowed: 'name = value' or '[section]'");
    const std::string name = trim(s.substr(0, eq));
    entries.push_back({section.empty() ? name : section + "." + name, trim(s.substr(eq + 1)), line, section, name});
  }
  return entries;
}

std::vector<IniEntry> readIni(const std::string& path) {
  if (existsNotRegular(path)) throw OptionError(regularFileProblem(path) + "; allowed: a regular file (an INI file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw OptionError(path + ": cannot open the file");
  std::stringstream buf;
  buf << in.rdbuf();
  return parseIni(buf.str(), path);
}

}  // namespace lwr
