#pragma once
// What the lwr-* programs share: design.md sec. 8's exit codes, the mapping
// of exceptions onto them, and the command line as typed (stored in every
// output file). A program's main is `return lwr::app::guarded("lwr-x", run, argc, argv);`.
#include <boost/program_options/errors.hpp>

#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include "experiments/scenario/options.h"
#include "model/lwr_parameters.h"

namespace lwr::app {

constexpr int kOk = 0, kRunFailed = 1, kBadInput = 2;

inline std::string commandLine(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

// Bad input (an option, a model file, the parser's own errors) is 2; any
// other failure, e.g. an output file that cannot be written, is 1.
template <class Main>
int guarded(const char* program, Main main, int argc, char** argv) {
  try {
    return main(argc, argv);
  } catch (const OptionError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kBadInput;
  } catch (const ParameterError& e) {
    std::cerr << program << ": --model.file: " << e.what() << "\n";
    return kBadInput;
  } catch (const boost::program_options::error& e) {
    std::cerr << program << ": " << e.what() << " (see --help)\n";
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kRunFailed;
  }
}

}  // namespace lwr::app
