#pragma once
// What the lwr-* programs share: the exit codes (0 ok, 1 failed, 2 bad input), the mapping
// of exceptions onto them, and the command line as typed (stored in every
// output file). A program's main is `return lwr::app::guarded("lwr-x", run, argc, argv);`.
#include <boost/program_options/errors.hpp>

#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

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
