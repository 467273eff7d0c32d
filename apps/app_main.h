#pragma once
// What the lwr-* programs share: the exit codes (0 ok, 1 failed, 2 bad input), the mapping
// of exceptions onto them, and the command line as typed (stored in every
// output file). A program's main is `return lwr::app::guarded("lwr-x", run, argc, argv);`.
#include <boost/program_options/errors.hpp>

#include <exception>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "experiments/scenario/options.h"
#include "model/input_error.h"
#include "model/lwr_parameters.h"

namespace lwr::app {

constexpr int kOk = 0, kRunFailed = 1, kBadInput = 2;

inline std::string commandLine(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

// The output file FILE of --output, checked before anything runs: a name, not
// a directory, in a directory that exists, and none of the inputs (option,
// file): FILE.tmp is renamed onto FILE at the end, so an input given as the
// output would be replaced by HDF5.
inline void checkOutputFile(const std::string& output,
                            const std::vector<std::pair<std::string, std::string>>& inputs,
                            const std::string& label = "--output") {
  namespace fs = std::filesystem;
  if (output.empty()) throw OptionError(label + ": the file name is empty; allowed: a file path (FILE.h5)");
  std::error_code ec;
  if (fs::is_directory(output, ec))
    throw OptionError(label + ": '" + output + "' is a directory; allowed: a file path (FILE.h5)");
  const fs::path dir = fs::absolute(output, ec).parent_path();
  if (!fs::is_directory(dir, ec))
    throw OptionError(label + ": directory '" + dir.string() + "' does not exist");
  for (const auto& [option, path] : inputs)
    if (!path.empty() && fs::exists(output, ec) && fs::exists(path, ec) && fs::equivalent(output, path, ec))
      throw OptionError(label + ": '" + output + "' is the input file of " + option +
                        "; allowed: another file (an input is never overwritten)");
}

// Bad input (model/input_error.h: an option, a model file, a grid file, the
// command-line parser's own errors) is 2; any other failure, e.g. an output
// file that cannot be written or a broken invariant, is 1.
template <class Main>
int guarded(const char* program, Main main, int argc, char** argv) {
  try {
    return main(argc, argv);
  } catch (const OptionError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kBadInput;
  } catch (const InputError& e) {  // ParameterError names the model file (and the option when one set it)
    std::cerr << program << ": " << e.what() << "\n";
    return kBadInput;
  } catch (const boost::program_options::error& e) {
    std::cerr << program << ": " << e.what() << " (see --help)\n";
    return kBadInput;
  } catch (const std::exception& e) {  // std::logic_error (a broken invariant), I/O: not the user's input
    std::cerr << program << ": " << e.what() << "\n";
    return kRunFailed;
  }
}

}  // namespace lwr::app
