#pragma once
// The one INI reader of the project: scenario and config files
// (experiments/scenario/options.h) and grid files (experiments/batch/grid.h).
// Syntax (Boost.Program_options config-file style): `name = value` lines,
// `[section]` lines that prefix the following names with "section.", `#`
// starting a comment anywhere on a line, blank lines ignored, spaces around
// names and values trimmed. Every error names the source and line.
//
// Numbers in these files are decimal, read by parseNumber below whatever the
// C locale says (std::from_chars): no hex, no locale decimal comma.
#include <string>
#include <vector>

namespace lwr {

struct IniEntry {
  std::string key, value;  // key: "section.name", or "name" before any section
  int line;                // 1-based
  std::string section;     // "" before the first [section]
  std::string name;        // the name as written, without the section prefix
};

// The entries of the INI text, in file order. `source` names the text in
// messages ("FILE:LINE: ..."). A line that is neither `name = value` nor
// `[section]` throws OptionError.
std::vector<IniEntry> parseIni(const std::string& text, const std::string& source);

// parseIni of the file at `path`; OptionError "PATH: cannot open the file".
std::vector<IniEntry> readIni(const std::string& path);

// Without leading and trailing spaces, tabs, CR, LF, FF, VT.
std::string trim(const std::string& s);

// The pieces between the separators, untrimmed ("a,,b" -> a, "", b; "" -> "").
std::vector<std::string> split(const std::string& s, char sep);

// Decimal numbers as in docs/options.md: optional sign, digits, optional
// fraction and exponent, nothing after; also "inf" and "nan" (callers check
// finiteness). Never hex, independent of the locale.
enum class NumberSyntax { Ok, NotANumber, BeyondDouble };
NumberSyntax parseNumber(const std::string& text, double& v);

}  // namespace lwr
